"""The launcher end to end, and ROS runs against in-process runs of the same seed.

Each robot's controller runs in its own process (and, in the hosted variant,
all in one process); the recorded trajectories and deliveries must equal an
in-process run of `sim_world.World` and `swarm_rl.RobotBatch` bit for bit
(launch_scripts.inprocess), given the float32 rounding of the messages.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from swarm_harness.bag.reader import read_run

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[2]
ROBOTS, SEED, DURATION = 4, 11, 30.0


def launch(out: Path, env: dict[str, str], *extra: str) -> subprocess.CompletedProcess:
    """Run the one-command launcher; its completed process (output captured)."""
    argv = [sys.executable, "-m", "launch_scripts.swarm", "--robots", str(ROBOTS)]
    argv += ["--seed", str(SEED), "--duration", str(DURATION), "--out", str(out), *extra]
    return subprocess.run(
        argv, cwd=ROOT, env=env, capture_output=True, text=True, timeout=240, check=False
    )


def in_process(tmp: Path, env: dict[str, str], *extra: str) -> tuple[np.ndarray, np.ndarray]:
    """The same run in one process; poses (T, N, 3) and deliveries by each tick's end.

    It runs in a child process with the launcher's environment, so both sides
    import the same sources (pytest itself may import an installed copy).
    """
    out = tmp / "reference.npz"
    argv = [sys.executable, "-m", "launch_scripts.inprocess", "--robots", str(ROBOTS)]
    argv += ["--seed", str(SEED), "--duration", str(DURATION), "--out", str(out), *extra]
    subprocess.run(argv, cwd=ROOT, env=env, check=True, capture_output=True, timeout=120)
    with np.load(out) as data:
        return data["pose"], data["delivered"]


def _env() -> dict[str, str]:
    return dict(os.environ, PYTHONPATH=str(ROOT), AMENT_PREFIX_PATH=sys.prefix)


@pytest.fixture(scope="module")
def per_process(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    out = tmp_path_factory.mktemp("launch") / "run"
    done = launch(out, _env(), "--method", "modular")
    assert done.returncode == 0, done.stdout + done.stderr
    return out, done.stdout


def test_launcher_runs_the_swarm_and_prints_a_summary(per_process) -> None:
    out, printed = per_process
    assert (out / "bag" / "metadata.yaml").is_file() and list((out / "bag").glob("*.mcap"))
    logs = {p.name for p in (out / "logs").iterdir()}
    assert logs == {f"controller_{i}.log" for i in range(ROBOTS)} | {"arena.log", "recorder.log"}
    figures = json.loads((out / "summary.json").read_text())
    arena = json.loads((out / "arena_summary.json").read_text())
    assert arena["ticks"] == figures["ticks"] == round(DURATION / 0.1)
    assert arena["stopped"] == "duration reached" and arena["faults"] == {}
    assert figures["delivered"] == arena["delivered_total"]
    assert f"delivered  {figures['delivered']} pucks" in printed
    assert "/robot_3/decision" in printed
    for i in range(ROBOTS):  # each controller's act time, as bench/bench_ros.py reads it
        assert _thinking(out / "logs" / f"controller_{i}.log", f"robot {i}") == arena["ticks"]


def _thinking(log: Path, who: str) -> int:
    """The ticks a controller's exit line says it thought for (its mean time must be > 0)."""
    pattern = rf"{who}: thinking took ([\d.]+) us CPU per tick over (\d+) ticks"
    line = re.search(pattern, log.read_text())
    assert line and float(line.group(1)) > 0, log.read_text()
    return int(line.group(2))


def test_ros_run_equals_in_process_run(per_process, tmp_path: Path) -> None:
    out, _ = per_process
    run = read_run(out, robots=ROBOTS)
    assert not np.isnan(run.pose).any(), "the bag misses observations"
    poses, delivered = in_process(tmp_path, _env(), "--as-messages")
    assert run.pose.shape == poses.shape
    np.testing.assert_array_equal(run.pose, poses)
    np.testing.assert_array_equal(run.delivered_total, delivered)
    assert sum(len(d.stage) for d in run.decisions.values()) > 0, "no collision stage happened"


def test_hosted_run_equals_in_process_run(tmp_path: Path) -> None:
    done = launch(tmp_path / "run", _env(), "--hosted", "--quiet")
    assert done.returncode == 0, done.stdout + done.stderr
    logs = {p.name for p in (tmp_path / "run" / "logs").iterdir()}
    assert logs == {"arena.log", "controller_0-3.log", "recorder.log"}
    ticks = round(DURATION / 0.1)
    assert _thinking(tmp_path / "run" / "logs" / "controller_0-3.log", "robots 0-3") == ticks
    run = read_run(tmp_path / "run", robots=ROBOTS)
    poses, delivered = in_process(tmp_path, _env(), "--as-messages")
    np.testing.assert_array_equal(run.pose, poses)
    np.testing.assert_array_equal(run.delivered_total, delivered)


def test_ros_run_equals_plain_in_process_run(per_process, tmp_path: Path) -> None:
    # Without the message rounding: holds while the robot core uses ranges and
    # headings only through thresholds (a float32 reading then decides the
    # same); if it fails, the world should hand out float32-exact readings.
    out, _ = per_process
    run = read_run(out, robots=ROBOTS)
    poses, delivered = in_process(tmp_path, _env())
    np.testing.assert_array_equal(run.pose, poses, err_msg="float32 rounding changed the run")
    np.testing.assert_array_equal(run.delivered_total, delivered)


def test_ros_fixed_point_run_decides_as_in_process(tmp_path: Path) -> None:
    """ucb.arithmetic: fixed through ROS: every stage's action and votes as in-process."""
    done = launch(tmp_path / "run", _env(), "--arithmetic", "fixed", "--quiet")
    assert done.returncode == 0, done.stdout + done.stderr
    run = read_run(tmp_path / "run", robots=ROBOTS)
    out = tmp_path / "fixed.npz"
    argv = [sys.executable, "-m", "launch_scripts.inprocess", "--robots", str(ROBOTS)]
    argv += ["--seed", str(SEED), "--duration", str(DURATION), "--out", str(out)]
    argv += ["--as-messages", "--arithmetic", "fixed"]
    subprocess.run(argv, cwd=ROOT, env=_env(), check=True, capture_output=True, timeout=120)
    with np.load(out) as data:
        np.testing.assert_array_equal(run.pose, data["pose"])
        robot, action, votes = (
            data["decision_robot"],
            data["decision_action"],
            data["decision_votes"],
        )
    assert len(robot) > 0, "no collision stage happened"
    for i in range(ROBOTS):
        ros = run.decisions.get(i)
        mine = robot == i
        assert ros is not None and len(ros.action) == mine.sum(), f"robot {i}: stage count"
        np.testing.assert_array_equal(ros.action, action[mine], err_msg=f"robot {i} actions")
        np.testing.assert_array_equal(ros.votes, votes[mine], err_msg=f"robot {i} votes")
