"""Memory accounting (`python -m swarm_rl.memory`); that it follows each method's real tables:
test_robot_methods_conformance.py."""

from __future__ import annotations

import subprocess
import sys

from swarm_rl import memory, registry
from swarm_rl.robot import ArenaGeometry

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


def test_cli_prints_every_method_and_table_1(source_env):
    out = subprocess.run(
        [sys.executable, "-m", "swarm_rl.memory"],
        capture_output=True,
        text=True,
        env=source_env,
        check=True,
    ).stdout
    for name in registry.names():
        assert name in out
    for robot in memory.TABLE_1_RAM:
        assert robot in out
    assert "43,046,721" in out and "128.0 KB" in out
