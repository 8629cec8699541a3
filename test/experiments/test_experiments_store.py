"""The results store: atomic parts, union with the compacted file, one row per run."""

from __future__ import annotations

import math
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from swarm_harness.experiments.analysis import convergence_hours, point
from swarm_harness.experiments.store import SCHEMA, ResultStore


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


def test_new_columns_round_trip_and_old_stores_read_as_null(tmp_path: Path) -> None:
    import pyarrow as pa

    from swarm_harness.experiments.store import FRESH_COLUMNS

    store = ResultStore(tmp_path / "new")
    fresh = row("a", 5)
    fresh.update(fresh_pucks=4, c_fraction=0.25, code_version="abc", config_hash="f00")
    store.append([fresh], "t")
    (back,) = store.rows()
    assert back["fresh_pucks"] == 4 and back["c_fraction"] == 0.25
    assert back["code_version"] == "abc" and store.versions() == {"abc"}
    # A store written before the new columns: they read as null.
    old_names = [n for n in SCHEMA.names if n not in (*FRESH_COLUMNS, "reading", "completed")]
    old_names = [n for n in old_names if n not in ("code_version", "config_hash")]
    old = ResultStore(tmp_path / "old")
    old.root.mkdir()
    values = {k: v for k, v in row("z", 7).items() if k in old_names}
    pq.write_table(pa.Table.from_pylist([values], schema=pa.schema(
        [SCHEMA.field(n) for n in old_names]
    )), old.main)  # fmt: skip
    (legacy,) = old.rows()
    assert legacy["pucks"] == 7 and legacy["fresh_pucks"] is None
    assert legacy["code_version"] is None and old.versions() == {None}


def test_resuming_onto_another_code_version_is_refused(tmp_path: Path) -> None:
    from swarm_contracts.configio import from_mapping
    from swarm_contracts.provenance import MixedVersionsError, code_version
    from swarm_harness.experiments.cli import main
    from swarm_harness.experiments.runner import run_sweep
    from swarm_harness.experiments.schema import Experiment

    experiment = from_mapping(Experiment, {
        "name": "one", "sweep": {"arenas": ["arena1"], "robots": [4], "seeds": {"count": 1}},
        "protocol": {"learning_hours": 0.0, "evaluation_minutes": 0.05},
        "comparisons": [{"name": "m", "methods": ["random"]}],
    }, "test")  # fmt: skip
    out = tmp_path / "out"
    stale = row("someone-else", 1)
    stale["code_version"] = "0123456789ab"
    ResultStore(out).append([stale], "old")
    try:
        run_sweep(experiment, out, workers=1, show_progress=False)
    except MixedVersionsError as error:
        message = str(error)
    assert "0123456789ab" in message and code_version() in message
    assert "--allow-mixed-versions" in message and "\n" not in message
    summary = run_sweep(experiment, out, workers=1, show_progress=False, allow_mixed_versions=True)
    assert summary.ran == 1
    assert ResultStore(out).versions() == {"0123456789ab", code_version()}
    # The command line: one line on stderr, exit status 2.
    (tmp_path / "one.json").write_text((out / "experiment.json").read_text())
    assert main(["run", str(tmp_path / "one.json"), "--out", str(out), "--no-progress"]) == 2


def test_commits_with_the_same_sources_are_one_version() -> None:
    from swarm_contracts.provenance import SOURCES, _git, same_sources

    head = _git("rev-parse", "HEAD")
    if head is None:
        pytest.skip("not a git checkout")
    # A commit that touched only docs or results has its parent's sources (a merge
    # lists only the files it resolved, not what it brought from its second parent).
    for commit in (
        _git("log", "--no-merges", "--format=%H", "-n", "50", "--", "docs") or ""
    ).split():
        touched = (_git("show", "--name-only", "--format=", commit) or "").split()
        if touched and not any(path.startswith(SOURCES) for path in touched):
            parent = _git("rev-parse", f"{commit}~1").strip()
            assert same_sources(commit[:12], parent[:12])
            break
    assert not same_sources("0123456789ab+dirty.abc", head.strip()[:12])
    assert not same_sources("swarm_rl 0.1.0", head.strip()[:12])


def _damaged_stores(tmp_path: Path) -> dict[str, Path]:
    """A results directory per kind of damage (issue 25), each with a good part beside it."""
    import pyarrow as pa

    good = tmp_path / "good"
    ResultStore(good).append([row("a", 1), row("b", 2)], "t1")
    ResultStore(good).compact()
    ResultStore(good).append([row("c", 3)], "t2")
    data = (good / "results.parquet").read_bytes()
    cases = {
        "truncated": data[: len(data) // 2],
        "flipped footer": data[:-4] + b"PAR2",
        "text": b"run_id,pucks\na,1\n",
        "empty": b"",
    }
    stores = {}
    for name, content in cases.items():
        stores[name] = tmp_path / name.replace(" ", "_")
        stores[name].mkdir()
        (stores[name] / "results.parquet").write_bytes(content)
    stores["bad value"] = tmp_path / "bad_value"
    ResultStore(stores["bad value"]).append([row("a", -5)], "t1")
    stores["dropped columns"] = tmp_path / "dropped"
    stores["dropped columns"].mkdir()
    pq.write_table(
        pa.table({"run_id": ["a"], "pucks": [1]}), stores["dropped columns"] / "results.parquet"
    )
    stores["a directory"] = tmp_path / "directory"
    (stores["a directory"] / "results.parquet").mkdir(parents=True)
    stores["damaged part"] = tmp_path / "part"
    ResultStore(stores["damaged part"]).append([row("a", 1)], "t1")
    (stores["damaged part"] / "parts" / "t2.parquet").write_bytes(b"PAR1 not really")
    return stores


def _snapshot(root: Path) -> dict[str, bytes]:
    return {str(p): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def test_damaged_stores_are_one_line_errors_and_stay_as_they_were(tmp_path, capsys) -> None:
    from swarm_harness.experiments.cli import main

    experiment = tmp_path / "one.yaml"
    experiment.write_text(
        "name: one\nsweep: {arenas: [arena1], robots: [4], seeds: {count: 1}}\n"
        "protocol: {learning_hours: 0.0, evaluation_minutes: 0.05}\n"
        "comparisons: [{name: m, methods: [random]}]\n"
    )
    good = tmp_path / "ran"
    assert main(["run", str(experiment), "--out", str(good), "--no-progress"]) == 0
    for damage, store in _damaged_stores(tmp_path).items():
        # the experiment as `run` stores it, so plots and report get as far as the rows
        (store / "experiment.json").write_bytes((good / "experiment.json").read_bytes())
        before = _snapshot(store)
        for command in (
            ["plots", str(store)],
            ["report", str(store), "--output", str(tmp_path / "report.md")],
            ["run", str(experiment), "--out", str(store), "--no-progress"],
        ):
            capsys.readouterr()
            assert main(command) == 2, (damage, command)
            err = capsys.readouterr().err.strip()
            assert err.startswith("error: ") and "\n" not in err, (damage, command, err)
            assert str(store) in err and "Traceback" not in err, (damage, err)
            assert "experiment.json" not in err, (damage, err)  # the rows were read
        assert _snapshot(store) == before, damage
