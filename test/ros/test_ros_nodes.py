"""The nodes: executables that start as `ros2 run` starts them, parameters from the config tree."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sim_world import load_world_config
from swarm_contracts import configio
from swarm_contracts.ros.settings import load_ros_config
from swarm_rl.config import load_robot_config
from swarm_rl.ros.processes import Group, child_environment, executable

pytestmark = pytest.mark.ros


def _run(argv: list[str], timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, *argv], env=child_environment(), capture_output=True, text=True,
        timeout=timeout, check=False,
    )  # fmt: skip


@pytest.mark.parametrize(
    ("package", "name"),
    [("sim_world", "arena"), ("swarm_rl", "controller"), ("swarm_rl", "recorder")],
)
def test_executable_resolves_through_the_ament_index(package: str, name: str) -> None:
    from ament_index_python.packages import get_package_prefix

    path = Path(executable(package, name))
    assert path == Path(get_package_prefix(package)) / "lib" / package / name
    assert path.read_text().startswith(f"#!{sys.executable}\n")  # the venv's, as installed
    assert "--ros-args" in _run([str(path), "--help"]).stdout


def test_arena_starts_and_names_the_missing_controllers() -> None:
    arena = executable("sim_world", "arena")
    done = _run([arena, "--robots", "3", "--ros-args", "-p", "arena.startup_timeout:=1.0"])
    assert done.returncode == 2
    assert "no controller matched for robots 0, 1, 2 after 1 s" in done.stderr + done.stdout


def test_arena_rejects_a_bad_world_setting_by_name() -> None:
    arena = executable("sim_world", "arena")
    done = _run([arena, "--ros-args", "-p", "world.pucks.count:=-4"])
    assert done.returncode == 2
    assert "pucks.count" in done.stderr + done.stdout


def test_controller_takes_its_id_from_the_namespace_and_stops_on_sigint(tmp_path: Path) -> None:
    group = Group(tmp_path, child_environment())
    controller = executable("swarm_rl", "controller")
    group.start("c", [sys.executable, controller, "--ros-args", "-r", "__ns:=/robot_3"])
    log = tmp_path / "c.log"
    deadline = time.monotonic() + 60
    while "ready" not in log.read_text():  # its log is the only sign it is up
        assert group.procs["c"].poll() is None and time.monotonic() < deadline, log.read_text()
        time.sleep(0.05)
    assert "robots [3] ready" in log.read_text()
    group.procs["c"].send_signal(signal.SIGINT)
    assert group.wait("c", timeout=20) == 0


def test_controller_without_a_robot_id_says_how_to_give_one() -> None:
    done = _run([executable("swarm_rl", "controller")])
    assert done.returncode == 2 and "__ns:=/robot_3" in done.stderr + done.stdout


def test_recorder_refuses_to_overwrite_a_bag(tmp_path: Path) -> None:
    done = _run([executable("swarm_rl", "recorder"), "--out", str(tmp_path)])
    assert done.returncode == 2 and "already exists" in done.stderr


@pytest.mark.parametrize(
    "ros_args",
    [["-p", "world.pucks.count:=3", "-p", "arena.mode:=realtime", "-p", "robots:=2",
      "-p", 'world.arena.bases:="[{centre: [0.3, 0.3], radius: 0.1}]"']],
    indirect=True,
)  # fmt: skip
def test_every_world_setting_is_a_described_parameter_and_overrides_apply(ros_args) -> None:
    from sim_world.ros.arena import ArenaNode

    config = load_world_config(None, "arena1")
    node = ArenaNode(config, load_ros_config().arena, robots=4, seed=0)
    try:
        for info in configio.fields(config):
            descriptor = node.describe_parameter(f"world.{info.name}")
            assert descriptor.read_only and descriptor.description.startswith(info.description)
        assert node.config.pucks.count == 3 and node.settings.mode == "realtime"
        assert node.robots == 2 and len(node.obs_pubs) == 2
        assert node.config.arena.bases[0].centre == (0.3, 0.3)
        assert node.config.arena.bases[0].radius == 0.1
        assert node.config.robot == config.robot  # untouched settings keep the YAML's values
    finally:
        node.destroy_node()


@pytest.mark.parametrize(
    "ros_args", [["-p", "robot.method.name:=random", "-p", "controller.learning:=false"]],
    indirect=True,
)  # fmt: skip
def test_controller_parameters_come_from_the_robot_config(ros_args) -> None:
    from swarm_rl.ros.controller import ControllerNode

    config = load_robot_config()
    node = ControllerNode(2, 5, config, load_ros_config().controller)
    try:
        assert node.get_parameter("use_sim_time").value is False  # time from observations
        assert node.config.method.name == "random" and node.brain.batch.learning is False
        assert node.robot == 2 and node.seed == 5
        names = {f"robot.{info.name}" for info in configio.fields(config)}
        assert names <= set(node._parameters)
    finally:
        node.destroy_node()


@pytest.mark.parametrize("ros_args", [[]], indirect=True)
def test_controllers_take_dt_and_arena_from_the_arenas_announcement(ros_args) -> None:
    # One key per quantity (issue 14): nothing of the world comes from the
    # controller's own world.yaml; the arena's announcement brings it.
    import json

    from swarm_msgs.msg import Announce

    from swarm_rl.ros.controller import ControllerNode, _options, build

    bases = [{"centre": [0.3, 0.3], "radius": 0.1}, {"centre": [0.9, 0.9], "radius": 0.2}]
    world = configio.with_overrides(load_world_config(None, "arena1"), {"arena.bases": bases})
    msg = Announce(role=Announce.ROLE_ARENA, run=9, node="/arena", robot_ids=[0, 1, 2],
                   settings=json.dumps(world.model_dump(mode="json")))  # fmt: skip
    single = ControllerNode(2, 5, load_robot_config(), load_ros_config().controller)
    hosted = build(_options(["--robots", "0-1"])[1])
    try:
        assert single.dt is None and single.brain.batch.geometry is None
        for node in [single, *hosted]:
            assert node.new_run(0, msg) is True and node.dt == world.dt
        shared = hosted[0].brain
        assert hosted[1].brain is shared and shared.ids == [0, 1] and single.brain.ids == [2]
        for brain in (single.brain.batch, shared.batch):
            assert brain.geometry.base_centres.tolist() == [[0.3, 0.3], [0.9, 0.9]]
            assert brain.geometry.base_radii.tolist() == [0.1, 0.2]
        assert shared.dt == shared.batch.dt == world.dt
        # a restarted arena at another tick: the robots take its dt (no robot setting holds one)
        other = configio.with_overrides(world, {"dt": 0.05})
        msg.run, msg.settings = 10, json.dumps(other.model_dump(mode="json"))
        assert single.new_run(9, msg) is True and single.refusal == ""
        assert single.dt == single.brain.dt == single.brain.batch.dt == 0.05
        # the arena's robots are the announcement's: robot 2 is not among 0-1
        msg.run, msg.robot_ids = 11, [0, 1]
        assert single.new_run(10, msg) is False
        refusal = "controller: robot 2: the arena /arena: it runs robots 0-1, not robot 2"
        assert single.refusal == refusal
    finally:
        for node in [single, *hosted]:
            node.destroy_node()


@pytest.mark.parametrize("ros_args", [[]], indirect=True)
def test_controllers_take_no_clock_unless_asked_and_then_follow_it(ros_args) -> None:
    # A lockstep tick wakes a controller once, for its observation: no /clock
    # reader by default (issue 15). ROS's use_sim_time, when set, still works.
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from rosgraph_msgs.msg import Clock

    from swarm_contracts.ros import runtime, topics
    from swarm_contracts.ros.stamps import stamp
    from swarm_rl.ros.controller import _options, build

    _, options = _options(["--robots", "0-3"])
    nodes = build(options)
    world = Node("clock_source")
    pub = world.create_publisher(Clock, topics.CLOCK, topics.CLOCK_QOS)
    executor = runtime.make_executor()
    for node in [*nodes, world]:
        executor.add_node(node)
    try:
        assert all(n.get_parameter("use_sim_time").value is False for n in nodes)
        nodes[1].set_parameters([Parameter("use_sim_time", value=True)])
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            pub.publish(Clock(clock=stamp(12.5)))
            executor.spin_once(timeout_sec=0.05)
            if nodes[1].get_clock().now().nanoseconds == 12_500_000_000:
                break
        assert nodes[1].get_clock().now().nanoseconds == 12_500_000_000
        # seen once the clock reached node 1: its reader, and none of the other 3
        assert world.count_subscribers(topics.CLOCK) == 1
        assert nodes[0].get_clock().now().nanoseconds > 10**18  # still the wall clock
    finally:
        for node in [*nodes, world]:
            node.destroy_node()
        executor.shutdown(timeout_sec=1.0)


CORE_PROBE = """
import sys
import rclpy
from swarm_contracts import configio
from swarm_contracts.ros.settings import load_ros_config
from swarm_rl.config import load_robot_config
from swarm_rl.ros.controller import ControllerNode
rclpy.init()
settings = configio.with_overrides(load_ros_config().controller, {"core": sys.argv[1]})
node = ControllerNode(0, 1, load_robot_config(), settings)
# the kernels are loaded before the node announces itself, or not at all (python)
print(node.brain.batch.core_request, "numba" in sys.modules, "swarm_rl.kernels" in sys.modules)
node.destroy_node()
rclpy.shutdown()
"""


@pytest.mark.parametrize(("core", "loaded"), [("python", "False False"), ("auto", "True True")])
def test_the_controller_core_setting_chooses_numpy_or_warmed_kernels(
    core: str, loaded: str
) -> None:
    done = _run(["-c", CORE_PROBE, core], timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split("\n")[-2] == f"{core} {loaded}", done.stdout
