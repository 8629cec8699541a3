"""The launcher's command line and process plan (no DDS: nothing is started)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _launcher(*args: str) -> subprocess.CompletedProcess:
    argv = [sys.executable, "-m", "launch_scripts.swarm", *args]
    return subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, timeout=60)


def _plan(*args: str) -> dict[str, list[str]]:
    sys.path.insert(0, str(ROOT))
    try:
        from launch_scripts import swarm
    finally:
        sys.path.remove(str(ROOT))
    return swarm.commands(swarm._parser().parse_args(["--out", "/tmp/x", *args]))


def test_refuses_an_existing_non_empty_run_directory(tmp_path: Path) -> None:
    (tmp_path / "old.txt").write_text("a previous run")
    done = _launcher("--robots", "2", "--out", str(tmp_path))
    assert done.returncode == 2 and "exists and is not empty" in done.stderr


@pytest.mark.parametrize(
    ("args", "message"),
    [(("--robots", "0"), "need at least 1"), (("--duration", "-5"), "must be positive")],
)
def test_refuses_bad_numbers(tmp_path: Path, args: tuple[str, ...], message: str) -> None:
    done = _launcher(*args, "--out", str(tmp_path / "run"))
    assert done.returncode == 2 and message in done.stderr


def test_one_process_per_robot_by_default_then_arena_last() -> None:
    plan = _plan("--robots", "3", "--seed", "9")
    assert list(plan) == ["recorder", "controller_0", "controller_1", "controller_2", "arena"]
    assert plan["controller_1"][-2:] == ["--robots", "1"]
    for name in ("controller_0", "arena"):
        assert plan[name][plan[name].index("--seed") + 1] == "9"
    assert "arena.recorders:=1" in plan["arena"]


def test_hosted_and_grouped_layouts() -> None:
    assert [n for n in _plan("--robots", "5", "--hosted") if n.startswith("c")] == [
        "controller_0-4"
    ]
    grouped = [n for n in _plan("--robots", "5", "--per-process", "2") if n.startswith("c")]
    assert grouped == ["controller_0-1", "controller_2-3", "controller_4"]
    plan = _plan("--robots", "2", "--no-record")
    assert "recorder" not in plan and "arena.recorders:=0" in plan["arena"]


def test_bag_time_and_standard_topics_reach_the_recorder_and_the_arena() -> None:
    plan = _plan("--robots", "2")
    assert plan["recorder"][-2:] == ["--log-time", "sim"]
    assert "arena.standard_topics:=true" in plan["arena"]
    plan = _plan("--robots", "2", "--bag-time", "receive", "--no-standard")
    assert plan["recorder"][-2:] == ["--log-time", "receive"]
    assert "arena.standard_topics:=false" in plan["arena"]
