"""The start-up handshake, a restarted arena, a recorder that dies (issue 12, items 3-5)."""

from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from swarm_rl.ros.processes import Group, child_environment, executable

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[2]
ARENA = ("sim_world", "arena")
CONTROLLER = ("swarm_rl", "controller")
RECORDER = ("swarm_rl", "recorder")
_DOMAINS = itertools.count(70)  # one DDS domain per test, apart from test_ros_faults'


def _argv(exe: tuple[str, str], *args: str) -> list[str]:
    return [sys.executable, executable(*exe), *args]


def _wait_for(predicate, timeout: float, what: str) -> None:
    # Polls files written by other processes; the test has no other way to see them.
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, f"timed out after {timeout} s waiting for {what}"
        time.sleep(0.1)


@pytest.fixture
def group(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setenv("ROS_DOMAIN_ID", str(next(_DOMAINS)))
    group = Group(tmp_path, child_environment())
    yield group
    group.stop_all(10.0)


def _spin_until_exit(group: Group, name: str, nodes: list, timeout: float = 120) -> int:
    """Spin in-process `nodes` until process `name` exits; its exit code."""
    from swarm_contracts.ros import runtime

    executor = runtime.make_executor()
    for node in nodes:
        executor.add_node(node)
    deadline = time.monotonic() + timeout
    try:
        while group.procs[name].poll() is None:
            assert time.monotonic() < deadline, f"{name} did not exit within {timeout} s"
            executor.spin_once(timeout_sec=0.05)
    finally:
        executor.shutdown(timeout_sec=1.0)
    return group.procs[name].returncode


def test_graph_lookalikes_are_no_controllers_and_no_recorder(group: Group, tmp_path: Path) -> None:
    # A publisher of the wrong type on /robot_0/command, a stray reader of its
    # observations and of /world/events: before the handshake the arena took
    # them for robot 0's controller and the recorder, and ran.
    import rclpy
    from rclpy.node import Node
    from std_msgs.msg import String
    from swarm_msgs.msg import RobotObservation, WorldEvents

    from swarm_contracts.ros import topics

    rclpy.init()
    try:
        node = Node("lookalike")
        node.create_publisher(String, "/robot_0/command", topics.LOCKSTEP)
        for _ in range(2):  # as many readers as a controller and a recorder
            node.create_subscription(RobotObservation, "/robot_0/observation", print,
                                     topics.LOCKSTEP)  # fmt: skip
        node.create_subscription(WorldEvents, topics.EVENTS, print, topics.LOCKSTEP)
        group.start("arena", _argv(
            ARENA, "--robots", "1", "--duration", "2", "--ros-args",
            "-p", "arena.recorders:=1", "-p", "arena.startup_timeout:=6.0",
        ))  # fmt: skip
        code = _spin_until_exit(group, "arena", [node])
        node.destroy_node()
    finally:
        rclpy.shutdown()
    log = (tmp_path / "arena.log").read_text()
    assert code == 2, log
    assert "no controller matched for robots 0 after 6 s" in log, log
    assert "none announced itself on /swarm/announce" in log, log


def _outside_controller(robot: int, protocol=None):
    """A controller from docs/ros.md alone: announces, answers zero commands, no decisions."""
    from outside import Announcement
    from rclpy.node import Node
    from swarm_msgs.msg import RobotCommand, RobotObservation

    from swarm_contracts.ros import topics

    node = Node("outside", namespace=f"/robot_{robot}")
    pub = node.create_publisher(RobotCommand, "command", topics.LOCKSTEP)

    def answer(obs) -> None:
        pub.publish(RobotCommand(tick=obs.tick, robot_id=robot, led_state=1, sender=77))

    node.create_subscription(RobotObservation, "observation", answer, topics.LOCKSTEP)
    node.announcement = Announcement(node, robot, 77, [f"/robot_{robot}/command"], protocol)
    return node


def test_a_controller_without_decisions_starts_a_recorded_run(group: Group, tmp_path: Path):
    import rclpy

    from swarm_harness.bag.reader import read_run

    group.start("recorder", _argv(RECORDER, "--out", str(tmp_path / "bag"), "--robots", "2"))
    group.start("c0", _argv(CONTROLLER, "--robot-id", "0"))
    group.start("arena", _argv(
        ARENA, "--robots", "2", "--duration", "3", "--summary", str(tmp_path / "a.json"),
        "--ros-args", "-p", "arena.recorders:=1", "-p", "arena.startup_timeout:=60.0",
    ))  # fmt: skip
    rclpy.init()
    try:
        node = _outside_controller(1)
        code = _spin_until_exit(group, "arena", [node])
        node.destroy_node()
    finally:
        rclpy.shutdown()
    assert code == 0, (tmp_path / "arena.log").read_text()
    group.stop_all(10.0)
    summary = json.loads((tmp_path / "a.json").read_text())
    assert summary["ticks"] == 30 and summary["faults"] == {}, summary
    run = read_run(tmp_path / "bag", robots=2)
    assert list(run.command_ticks[1]) == list(range(30))  # recorded from tick 0


def test_a_protocol_version_mismatch_is_refused(group: Group, tmp_path: Path) -> None:
    import rclpy

    group.start("arena", _argv(ARENA, "--robots", "1", "--duration", "2"))
    rclpy.init()
    try:
        node = _outside_controller(0, protocol=99)
        code = _spin_until_exit(group, "arena", [node])
        node.destroy_node()
    finally:
        rclpy.shutdown()
    log = (tmp_path / "arena.log").read_text()
    assert code == 2, log
    assert "/robot_0/outside (sender 77) speaks handshake protocol 99, this arena 1" in log, log


def test_surviving_controllers_rejoin_a_restarted_arena(group: Group, tmp_path: Path) -> None:
    group.start("hosted", _argv(CONTROLLER, "--robots", "0-1", "--seed", "3"))
    group.start("c2", _argv(CONTROLLER, "--robot-id", "2", "--seed", "3"))
    first = _argv(ARENA, "--robots", "3", "--seed", "3", "--duration", "400")
    group.start("arena", first)
    log = tmp_path / "arena.log"
    _wait_for(lambda: "t = 40 of" in log.read_text(), 120, "the first run to be underway")
    group.procs["arena"].send_signal(signal.SIGKILL)
    group.procs["arena"].wait()
    group.start("again", _argv(
        ARENA, "--robots", "3", "--seed", "3", "--duration", "20",
        "--summary", str(tmp_path / "again.json"),
    ))  # fmt: skip
    assert group.wait("again", timeout=180) == 0, (tmp_path / "again.log").read_text()
    summary = json.loads((tmp_path / "again.json").read_text())
    # before: every robot timed out and was absent (the controllers took the new
    # arena's ticks for old ones), and the run still exited 0
    assert summary["ticks"] == 200 and summary["absent"] == [], summary
    assert summary["faults"] == {}, summary
    for name in ("hosted", "c2"):
        assert "the arena restarted" in (tmp_path / f"{name}.log").read_text()


def test_the_arenas_dt_reaches_every_robot(group: Group, tmp_path: Path) -> None:
    # One key per quantity: the dt is the arena's (world.dt, in its announcement);
    # -p world.dt on the arena alone runs every robot on that tick (issue 26).
    group.start("hosted", _argv(CONTROLLER, "--robots", "0-1"))
    group.start("arena", _argv(
        ARENA, "--robots", "2", "--duration", "2", "--summary", str(tmp_path / "a.json"),
        "--ros-args", "-p", "world.dt:=0.05",
    ))  # fmt: skip
    assert group.wait("arena", timeout=120) == 0, (tmp_path / "arena.log").read_text()
    summary = json.loads((tmp_path / "a.json").read_text())
    assert summary["ticks"] == 40 and summary["absent"] == [], summary
    assert summary["faults"] == {}, summary


def test_a_controller_refuses_an_arena_without_its_robot(group: Group, tmp_path: Path) -> None:
    # The arena's robot ids come with its announcement: a controller started for a
    # robot the arena does not run (a typo in --robot-id) says so in one line, exit 2.
    group.start("c4", _argv(CONTROLLER, "--robot-id", "4"))
    log = tmp_path / "c4.log"
    # ready before the arena starts: the arena gives up on it after 15 s
    _wait_for(lambda: "ready" in log.read_text(), 120, "the controller to be ready")
    group.start("arena", _argv(
        ARENA, "--robots", "2", "--duration", "2",
        "--ros-args", "-p", "arena.startup_timeout:=15.0",
    ))  # fmt: skip
    assert group.wait("c4", timeout=120) == 2
    log = log.read_text()
    refusal = "ERROR: controller: robot 4: the arena /arena: it runs robots 0-1, not robot 4\n"
    assert refusal in log and "Traceback" not in log, log
    assert group.wait("arena", timeout=120) == 2  # no controller announced itself for it


def test_a_recorder_that_dies_stops_the_run(group: Group, tmp_path: Path) -> None:
    group.start("recorder", _argv(RECORDER, "--out", str(tmp_path / "bag"), "--robots", "2"))
    group.start("c", _argv(CONTROLLER, "--robots", "0-1"))
    group.start("arena", _argv(
        ARENA, "--robots", "2", "--duration", "400", "--summary", str(tmp_path / "a.json"),
        "--ros-args", "-p", "arena.recorders:=1",
    ))  # fmt: skip
    log = tmp_path / "arena.log"
    _wait_for(lambda: "t = 40 of" in log.read_text(), 120, "the run to be underway")
    group.procs["recorder"].send_signal(signal.SIGKILL)
    assert group.wait("arena", timeout=60) == 3, log.read_text()
    summary = json.loads((tmp_path / "a.json").read_text())
    assert summary["stopped"] == "recorder lost" and summary["time"] < 400, summary
    assert "/recorder died (no sign of life for 5 s" in log.read_text()


def _pids_of(root: int, word: str) -> list[int]:
    """Processes below `root` whose command line contains `word` (from /proc)."""
    parents: dict[int, int] = {}
    for entry in filter(str.isdigit, os.listdir("/proc")):
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
        except OSError:
            continue
        parents[int(entry)] = int(stat[stat.rindex(")") + 2 :].split()[1])
    below, todo = set(), [root]
    while todo:
        parent = todo.pop()
        for pid, ppid in parents.items():
            if ppid == parent and pid not in below:
                below.add(pid)
                todo.append(pid)
    found = []
    for pid in below:
        try:
            if word in Path(f"/proc/{pid}/cmdline").read_text():
                found.append(pid)
        except OSError:
            continue
    return found


def test_the_launcher_reports_a_dead_recorder_in_one_line(tmp_path: Path) -> None:
    out = tmp_path / "run"
    launcher = subprocess.Popen(
        [sys.executable, "-m", "launch_scripts.swarm", "--robots", "2", "--hosted",
         "--duration", "600", "--out", str(out), "--quiet"],
        cwd=ROOT, env=child_environment() | {"ROS_DOMAIN_ID": "79"}, start_new_session=True,
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    try:
        log = out / "logs" / "arena.log"
        _wait_for(lambda: log.is_file() and "t = 60 of" in log.read_text(), 120, "the run")
        (recorder,) = _pids_of(launcher.pid, "lib/swarm_rl/recorder")
        os.kill(recorder, signal.SIGKILL)
        output, _ = launcher.communicate(timeout=120)
    finally:
        if launcher.poll() is None:
            launcher.kill()
    assert launcher.returncode == 3, output
    assert "Traceback" not in output, output
    lines = [line for line in output.splitlines() if "recorder died" in line]
    assert len(lines) == 1 and "swarm_harness.bag recover" in lines[0], output
