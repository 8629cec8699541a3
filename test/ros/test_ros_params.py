"""Parameters and command lines: what a user types wrong is a one-line error, status 2.

Integers are accepted where a float is declared, unknown parameters under the
project's prefixes are refused by name, and the configuration's bounds are
in the parameter descriptors (docs/ros.md, "Faults").
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from sim_world import load_world_config
from swarm_contracts.ros.settings import load_ros_config
from swarm_rl.config import load_robot_config
from swarm_rl.ros.processes import child_environment, executable

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[2]
ARENA = ("sim_world", "arena")
CONTROLLER = ("swarm_rl", "controller")
RECORDER = ("swarm_rl", "recorder")
BAD_YAML = "arena: [\n"
WRONG_TYPE = "arena:\n  ros__parameters:\n    world.dt: fast\n"


@pytest.mark.parametrize(
    "ros_args",
    [["-p", "arena.duration:=60", "-p", "arena.command_timeout:=10", "-p", "world.dt:=1",
      "-p", "controller.save_period:=30"]],
    indirect=True,
)  # fmt: skip
def test_an_integer_is_taken_where_a_float_is_declared(ros_args) -> None:
    from rcl_interfaces.msg import ParameterType

    from sim_world.ros.arena import ArenaNode
    from swarm_rl.ros.controller import ControllerNode

    arena = ArenaNode(load_world_config(None, "arena1"), load_ros_config().arena, 1, 0)
    controller = ControllerNode(0, 0, load_robot_config(), load_ros_config().controller)
    try:
        assert arena.settings.duration == 60.0 and arena.settings.command_timeout == 10.0
        assert arena.config.dt == 1.0 and controller.settings.save_period == 30.0
        for node, name in ((arena, "arena.duration"), (controller, "controller.save_period")):
            value = node.get_parameter(name).get_parameter_value()
            assert value.type == ParameterType.PARAMETER_DOUBLE  # declared as the float
    finally:
        arena.destroy_node()
        controller.destroy_node()


@pytest.mark.parametrize("ros_args", [[]], indirect=True)
def test_the_configuration_bounds_are_in_the_descriptors(ros_args) -> None:
    from sim_world.ros.arena import ArenaNode

    node = ArenaNode(load_world_config(None, "arena1"), load_ros_config().arena, 1, 0)
    try:
        dt = node.describe_parameter("world.dt")
        assert (dt.floating_point_range[0].from_value, dt.floating_point_range[0].to_value) == (
            0.0,
            10.0,
        )
        assert dt.additional_constraints == "> 0, <= 10"
        count = node.describe_parameter("world.pucks.count").integer_range[0]
        assert (count.from_value, count.to_value) == (0, 10000)
        timeout = node.describe_parameter("arena.command_timeout").floating_point_range[0]
        assert timeout.from_value == 0.0 and timeout.to_value == float("inf")
        assert node.describe_parameter("robots").integer_range[0].from_value == 1
        mode = node.describe_parameter("arena.mode")
        assert mode.additional_constraints == "one of: lockstep, realtime"
        assert not node.describe_parameter("world.arena.side").integer_range
    finally:
        node.destroy_node()


def _files(tmp_path: Path) -> dict[str, str]:
    (tmp_path / "bad.yaml").write_text(BAD_YAML)
    (tmp_path / "wrong.yaml").write_text(WRONG_TYPE)
    return {"BAD": str(tmp_path / "bad.yaml"), "WRONG": str(tmp_path / "wrong.yaml")}


CASES = [
    (ARENA, ["--ros-args", "-p", "world.pucks.cout:=30"], "world.pucks.cout: no such parameter"),
    (CONTROLLER, ["--robot-id", "0", "--ros-args", "-p", "robot.method.nmae:=random"],
     "robot.method.nmae: no such parameter"),
    (ARENA, ["--robots", "5000"], "cannot fit arena arena1"),
    (ARENA, ["--ros-args", "--params-file", "BAD"], "bad ROS arguments: Couldn't parse params"),
    (CONTROLLER, ["--ros-args", "--params-file", "BAD"], "bad ROS arguments"),
    (RECORDER, ["--out", "OUT", "--ros-args", "--params-file", "BAD"], "bad ROS arguments"),
    (ARENA, ["--ros-args", "--params-file", "WRONG"], "world.dt: Input should be a valid number"),
    (ARENA, ["--ros-args", "-p", 'world.dt:="0.1'], "Couldn't parse parameter override rule"),
    (ARENA, ["--ros-args", "-p", "world.dt:=abc"], "world.dt: Input should be a valid number"),
    (ARENA, ["--ros-args", "-p", "seed:=1.5"], "seed: expected int, got 1.5"),
    (ARENA, ["--ros-args", "-p", 'world.arena.bases:="[{centre: [0.3"'],
     "world.arena.bases: not valid YAML"),
    (CONTROLLER, ["--ros-args", "-p", "robot_id:=abc"], "robot_id: expected int, got 'abc'"),
    (RECORDER, ["--out", "/proc/none/bag"], "--out /proc/none/bag: cannot create the bag"),
    (RECORDER, ["--out", "OUT", "--robots", "-3"], "--robots -3: must be 0"),
    (None, ["--robots", "5000", "--out", "OUT"], "--robots 5000: 5000 robots"),
    (None, ["--out", "/proc/none/run"], "--out /proc/none/run: cannot create it"),
    (None, ["--startup-timeout", "-1", "--out", "OUT"], "--startup-timeout -1.0: must be"),
    (None, ["--arena", "nosuch", "--out", "OUT"], "--arena nosuch: "),
    # issue 25: these three were tracebacks
    (CONTROLLER, ["--robots", "3-1"], "'3-1' in '3-1' runs backwards (write 1-3)"),
    (CONTROLLER, ["--robot-id", "-1"], "--robot-id -1: a robot id is 0 or more"),
    (CONTROLLER, ["--ros-args", "-r", "__ns:=/robot_12345678901234567890"],
     "robot ids are below 2^31"),
    (ARENA, ["--ros-args", "-p", 'world.arena.bases:="[{centre: [99, 99], radius: 0.15}]"'],
     "arenas.arena1.bases.0.centre: (99.0, 99.0) is outside the arena"),
]  # fmt: skip


@pytest.mark.parametrize(("exe", "args", "message"), CASES)
def test_bad_input_is_a_one_line_error_with_status_2(
    tmp_path: Path, exe: tuple[str, str] | None, args: list[str], message: str
) -> None:
    names = _files(tmp_path) | {"OUT": str(tmp_path / "out")}
    args = [names.get(a, a) for a in args]
    program = ["-m", "launch_scripts.swarm"] if exe is None else [executable(*exe)]
    done = subprocess.run(
        [sys.executable, *program, *args], env=child_environment(), cwd=ROOT,
        capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    output = done.stdout + done.stderr
    assert done.returncode == 2, output
    assert "Traceback" not in output, output
    # the error is one line (argparse's usage lines before it aside)
    errors = [line for line in output.splitlines() if line.strip() and " INFO: " not in line]
    errors = [line for line in errors if not line.startswith(("usage:", " "))]
    assert len(errors) == 1 and message in errors[0], output


def test_the_launcher_stops_at_once_when_a_node_refuses_its_input(tmp_path: Path) -> None:
    # the controller cannot load its learner state: status 2 at start-up; the
    # arena would otherwise wait arena.startup_timeout (120 s) for it
    out = tmp_path / "run"
    argv = ["--robots", "2", "--out", str(out), "--policy-in", str(tmp_path / "no_{robot}.npz")]
    done = subprocess.run(
        [sys.executable, "-m", "launch_scripts.swarm", *argv], env=child_environment(),
        cwd=ROOT, capture_output=True, text=True, timeout=60, check=False,
    )  # fmt: skip
    output = done.stdout + done.stderr
    assert done.returncode == 2 and "Traceback" not in output, output
    assert "not a readable learner state file" in output.splitlines()[-1], output


def test_a_quiet_launcher_shows_the_arena_log_when_the_arena_fails(tmp_path: Path) -> None:
    # the world cannot be placed: the arena exits 2; with --quiet its log went to a
    # file only, so the launcher prints its last lines (the error among them)
    argv = ["--robots", "1", "--no-record", "--quiet", "--out", str(tmp_path / "run"),
            "--world.pucks.count", "10000", "--world.pucks.spawn_attempts", "1"]  # fmt: skip
    done = subprocess.run(
        [sys.executable, "-m", "launch_scripts.swarm", *argv], env=child_environment(),
        cwd=ROOT, capture_output=True, text=True, timeout=60, check=False,
    )  # fmt: skip
    assert done.returncode == 2, done.stdout + done.stderr
    shown = [line for line in done.stdout.splitlines() if line.startswith("[swarm] arena.log: ")]
    assert any("ERROR: no free spot for a puck" in line for line in shown), done.stdout
