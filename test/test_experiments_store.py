"""The results store: atomic parts, union with the compacted file, one row per run."""

from __future__ import annotations

import math
from pathlib import Path

import pyarrow.parquet as pq

from swarm_rl.experiments.analysis import convergence_hours, point
from swarm_rl.experiments.store import SCHEMA, ResultStore


def row(run_id: str, pucks: int, wall: float = 1.0) -> dict:
    values = {name: None for name in SCHEMA.names}
    values.update(
        run_id=run_id, arena="arena1", robots=4, method="random", reward="none",
        actions="none", seed=0, learning_hours=0.0, evaluation_minutes=1.0,
        curve_window_minutes=1.0, world="{}", robot="{}", pucks=pucks, pucks_learning=0,
        stages=3, mean_c_s=1.5, mean_p_s=20.0, learning_stages=0, learner_states=0,
        learner_bytes=0, curve=[], wall_seconds=wall,
    )  # fmt: skip
    return values


def test_parts_union_dedup_and_compact(tmp_path: Path) -> None:
    store = ResultStore(tmp_path / "out")
    assert store.finished() == set() and store.table().num_rows == 0
    store.append([row("b", 2), row("a", 1)], "task1")
    store.append([row("c", 3)], "task2")
    # A run finished twice (two sweeps into one directory) is kept once.
    store.append([row("a", 1, wall=9.0)], "task3")
    # A part killed mid-write leaves only a temporary file, which is ignored.
    (store.parts / ".task4.parquet.tmp").write_bytes(b"PAR1 truncated")
    assert store.finished() == {"a", "b", "c"}
    table = store.table()
    assert table.column("run_id").to_pylist() == ["a", "b", "c"]
    assert table.column("pucks").to_pylist() == [1, 2, 3]
    assert store.compact() == 3
    assert not list(store.parts.glob("*.parquet"))
    assert pq.read_table(store.main).column("run_id").to_pylist() == ["a", "b", "c"]
    store.append([row("d", 4)], "task5")
    assert [r["run_id"] for r in store.rows()] == ["a", "b", "c", "d"]


def test_point_mean_and_standard_error() -> None:
    p = point(8, [1.0, 2.0, 3.0, 6.0])
    assert p.mean == 3.0 and p.n == 4
    assert math.isclose(p.se, math.sqrt(14.0 / 3.0) / 2.0)
    assert math.isnan(point(8, [5.0]).se)


def test_convergence_hours() -> None:
    rising_then_flat = [1, 3, 5, 7, 9, 10, 10, 10, 10, 10, 10, 10]
    # 90 % of the plateau (10) is 9: the 3-window mean first stays >= 9 from
    # windows 4..6 (mean 9.67), so the curve has converged after 7 windows.
    assert math.isclose(convergence_hours(rising_then_flat, 1 / 3), 7 / 3)
    assert convergence_hours([10] * 8, 0.5) == 1.5
    # A method that gets worse while learning converges when it stops falling.
    falling = [30, 25, 20, 15, 10, 10, 10, 10, 10, 10, 10, 10]
    assert convergence_hours(falling, 1.0) == 7.0
    assert math.isinf(convergence_hours([1, 1, 1, 1, 1, 1, 1, 40], 1.0))
    assert math.isnan(convergence_hours([1, 2, 3], 1.0))
