"""Memory accounting (`python -m swarm_rl.memory`) follows the learners' real tables."""

from __future__ import annotations

import subprocess
import sys

import pytest

from sim_world.configio import with_overrides
from swarm_rl import memory
from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch

GEOMETRY = ArenaGeometry(1.2247, [[0.61, 0.61]], [0.15])


def by_key() -> dict[tuple[str, str], memory.MemoryRow]:
    return {(r.method, r.state): r for r in memory.rows()}


def test_state_counts_are_the_papers():
    rows = by_key()
    assert rows["modular", "binary"].states == 16
    assert rows["modular", "extended"].states == 72
    assert rows["r_learning", "binary"].states == 256
    assert rows["q_learning_ct", "extended"].states == 43_046_721
    assert not rows["r_learning", "extended"].implemented


@pytest.mark.parametrize(
    ("method", "state"),
    [
        ("modular", "binary"),
        ("modular", "extended"),
        ("r_learning", "binary"),
        ("q_learning_ct", "binary"),
        ("r_learning_algorithmic", "binary"),
        ("random", "none"),
    ],
)
def test_bytes_match_a_real_robot(method, state):
    over = {"method.name": method}
    if state == "extended":
        over["method.state"] = "extended"
    robot = RobotBatch(with_overrides(RobotConfig(), over), GEOMETRY, [0], [0])
    real = sum(a.nbytes for a in robot.learner_arrays().values())
    assert by_key()[method, state].bytes_here == real


def test_cli_prints_every_method_and_table_1(source_env):
    out = subprocess.run(
        [sys.executable, "-m", "swarm_rl.memory"],
        capture_output=True,
        text=True,
        env=source_env,
        check=True,
    ).stdout
    for name in ("modular", "r_learning", "q_learning_ct", "r_learning_algorithmic"):
        assert name in out
    for robot in memory.TABLE_1_RAM:
        assert robot in out
    assert "43,046,721" in out and "128.0 KB" in out
