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


def _after_ros_args(command: list[str]) -> list[str]:
    return command[command.index("--ros-args") + 1 :] if "--ros-args" in command else []


def test_generated_setting_flags_reach_the_nodes_as_their_parameters() -> None:
    plan = _plan(
        "--robots", "2", "--robot.ucb.exploration", "0.00001", "--robot.r_learning.myopic",
        "true", "--world.pucks.count", "7", "--world.physics.push", "false",
    )  # fmt: skip
    for name in ("controller_0", "controller_1"):
        params = _after_ros_args(plan[name])
        assert params == [
            "-p",
            "robot.ucb.exploration:=1.0e-05",
            "-p",
            "robot.r_learning.myopic:=true",
        ]
    arena = _after_ros_args(plan["arena"])
    assert arena[-4:] == ["-p", "world.physics.push:=false", "-p", "world.pucks.count:=7"]


def test_a_setting_flag_for_a_shortcut_travels_as_the_shortcut() -> None:
    plan = _plan("--robots", "1", "--robot.method.name", "r_learning", "--robot.reward.kind", "ei")
    command = plan["controller_0"]
    assert command[command.index("--method") + 1] == "r_learning"
    assert command[command.index("--reward") + 1] == "ei"
    assert "--ros-args" not in command
    assert _plan("--robots", "1")["controller_0"][-4:-2] != ["--ros-args"]  # nothing given
    default = _plan("--robots", "1")["controller_0"]
    assert default[default.index("--method") + 1] == "modular"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--reward", "omega", "--robot.reward.kind", "delta"), "disagree"),
        (("--robot.reward.kind", "delt"), "robot.reward.kind"),
        (("--robot.ucb.exploration", "-1"), "robot.ucb.exploration"),
        (("--world.pucks.count", "-3"), "world.pucks.count"),
        (("--world.robot.radius", "abc"), "world.robot.radius"),
    ],
)
def test_refuses_bad_settings_before_starting_anything(
    tmp_path: Path, args: tuple[str, ...], message: str
) -> None:
    out = tmp_path / "run"
    done = _launcher("--robots", "2", *args, "--out", str(out))
    assert done.returncode == 2 and message in done.stderr, done.stderr
    assert not (out / "logs").exists()  # no process was started


def test_parameter_text_reads_back_as_the_same_values() -> None:
    """What the launcher writes after ``-p key:=`` is read (YAML 1.1) as the setting's value."""
    import yaml

    from sim_world.config import WORLD_FLAGS_SKIP, load_world_config
    from swarm_contracts.configio import fields, parameter_arguments, skipped
    from swarm_rl.config import load_robot_config

    samples = {"a": 1e-05, "b": 2.5e20, "c": 0.1, "d": True, "e": 7, "f": "omega", "g": (1.5, 2.0)}
    for config in (load_robot_config(), load_world_config()):
        samples.update(
            {i.name: i.default for i in fields(config) if not skipped(i.name, WORLD_FLAGS_SKIP)}
        )
    assert "physics.push" in samples and "ucb.exploration" in samples
    args = parameter_arguments(samples)
    for flag, assignment in zip(args[::2], args[1::2], strict=True):
        key, _, text = assignment.partition(":=")
        value = samples[key]
        read = yaml.safe_load(text)
        if isinstance(value, tuple):
            value = list(value)
        assert flag == "-p" and read == value and type(read) is type(value), (key, text)
