"""One real 36-robot run, four implementations of the fixed-point learner, the same decisions.

The run: arena 1, 36 robots, seed 3, 420 simulated seconds with learning
on, the modular method in fixed point (`ucb.arithmetic: fixed`). Its
collision stages (at least 10,000) are decided

1. by the batched Python mode, in process (`swarm_harness.firmware.trace`,
   whose D records carry its action and votes and every stage's inputs);
2. by the ROS controllers, one process per robot, through the launcher,
   as recorded in the bag's decision records;
3. by the C library built for the host, replaying the trace;
4. by the C library built for the ATmega328P, under simavr.

Every stage's action and eight votes must be identical in all four.
Marked slow (about 4 min on 2 cores): CI runs it.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from swarm_contracts.ros import lifeline
from swarm_harness.bag.reader import read_run
from swarm_harness.firmware import build as firmware
from swarm_harness.firmware import trace
from swarm_rl.ros.processes import child_environment

pytestmark = [pytest.mark.ros, pytest.mark.slow]
ROOT = Path(__file__).resolve().parents[2]
ROBOTS, SEED, TICKS = 36, 3, 4200


def _first_difference(got: list, want: list, what: str) -> str:
    for k, (g, w) in enumerate(zip(got, want, strict=False)):
        if g != w:
            return f"{what}: stage {k} of the trace: {g}, Python {w}"
    return f"{what}: {len(got)} decisions, Python {len(want)}"


def test_a_36_robot_ros_run_decides_as_python_the_host_build_and_the_avr(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    records = trace.record(robots=ROBOTS, seeds=(SEED,), ticks=TICKS, learning_ticks=TICKS)
    path = trace.write(tmp_path / "trace.txt", records)
    python = firmware.expected(path)  # robot 0's stages in order, then robot 1's, ...
    assert len(python) >= 10_000, len(python)

    monkeypatch.setenv("ROS_DOMAIN_ID", "78")
    out = tmp_path / "run"
    argv = [sys.executable, "-m", "launch_scripts.swarm", "--robots", str(ROBOTS), "--seed",
            str(SEED), "--duration", str(TICKS / 10), "--arithmetic", "fixed", "--out",
            str(out), "--quiet"]  # fmt: skip
    env = lifeline.child_environment(child_environment())  # stops if pytest is killed
    done = subprocess.run(argv, cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=900)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    run = read_run(out, robots=ROBOTS)
    ros = []
    for robot in range(ROBOTS):
        decisions = run.decisions[robot]
        ros += [
            (int(action), tuple(int(v) for v in votes))
            for action, votes in zip(decisions.action, decisions.votes, strict=True)
        ]
    assert ros == python, _first_difference(ros, python, "ROS")

    build = tmp_path / "build"
    host = firmware.run_host(path, build)
    assert host == python, _first_difference(host, python, "host C")
    avr = firmware.run_avr(path, build)
    assert avr.decisions == python, _first_difference(avr.decisions, python, "AVR")
