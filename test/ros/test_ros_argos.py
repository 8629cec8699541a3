"""The ROS swarm on the paper's simulator: the launcher's --world.backend argos.

The plan test starts nothing (no DDS); the run needs ROS in an isolated network
namespace (marker ``ros``) and the argos backend's extension (marker ``argos``).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_the_backend_flag_reaches_the_arena_as_its_parameter() -> None:
    sys.path.insert(0, str(ROOT))
    try:
        from launch_scripts import swarm
    finally:
        sys.path.remove(str(ROOT))
    options = swarm._parser().parse_args(["--out", "/tmp/x", "--world.backend", "argos"])
    plan = swarm.commands(options)
    assert "world.backend:=argos" in plan["arena"]


@pytest.mark.ros
@pytest.mark.argos
def test_a_16_robot_ros_run_on_argos_delivers_and_records_a_bag(
    tmp_path: Path, source_env: dict[str, str]
) -> None:
    out = tmp_path / "run"
    argv = [sys.executable, "-m", "launch_scripts.swarm", "--robots", "16", "--hosted",
            "--world.backend", "argos", "--duration", "30", "--quiet",
            "--startup-timeout", "300", "--out", str(out)]  # fmt: skip
    done = subprocess.run(argv, cwd=ROOT, env=source_env, capture_output=True, text=True,
                          timeout=900)  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    arena = json.loads((out / "arena_summary.json").read_text())
    assert arena["ticks"] == 300 and arena["delivered_total"] > 0, arena
    summary = subprocess.run([sys.executable, "-m", "swarm_harness.bag", "summary", str(out)],
                             cwd=ROOT, env=source_env, capture_output=True, text=True,
                             timeout=300)  # fmt: skip
    assert summary.returncode == 0, summary.stderr[-2000:]
    assert "delivered" in summary.stdout
    bag = b"".join(p.read_bytes() for p in (out / "bag").glob("*.mcap"))
    assert b'"backend": "argos"' in bag  # the arena announced the ARGoS world's settings
