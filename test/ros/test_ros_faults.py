"""Faults: a controller killed and restarted, malformed commands, missing and duplicate robots."""

from __future__ import annotations

import itertools
import json
import math
import os
import signal
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from swarm_harness.bag.reader import read_run
from swarm_rl.ros.processes import Group, child_environment, executable

pytestmark = pytest.mark.ros
ARENA = ("sim_world", "arena")
CONTROLLER = ("swarm_rl", "controller")
RECORDER = ("swarm_rl", "recorder")


def _argv(exe: tuple[str, str], *args: str) -> list[str]:
    return [sys.executable, executable(*exe), *args]


def _wait_for(predicate, timeout: float, what: str, group: Group | None = None) -> None:
    # Polls files written by other processes; the test has no other way to see them.
    deadline = time.monotonic() + timeout
    while not predicate():
        dead = {n: c for n, c in (group.exit_codes() if group else {}).items() if c is not None}
        assert not dead, f"processes ended while waiting for {what}: {dead}"
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(0.05)


_DOMAINS = itertools.count(40)  # one DDS domain per test (and per retry)


@pytest.fixture
def group(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    # Writers of an earlier test's killed processes linger in discovery for a
    # while; in a domain of its own a test sees only its own nodes (the
    # in-process probes and rogues included: rclpy reads the variable too).
    monkeypatch.setenv("ROS_DOMAIN_ID", str(next(_DOMAINS)))
    group = Group(tmp_path, child_environment())
    yield group
    group.stop_all(10.0)


def test_killed_controller_restarts_from_its_saved_state_and_the_run_goes_on(
    group: Group, tmp_path: Path
) -> None:
    policy = tmp_path / "robot_1.npz"
    group.start("recorder", _argv(RECORDER, "--out", str(tmp_path / "bag"), "--robots", "3"))
    for robot in (0, 2):
        group.start(f"c{robot}", _argv(CONTROLLER, "--robot-id", str(robot), "--seed", "4"))
    saving = ["--ros-args", "-p", "controller.save_period:=2.0"]
    first = _argv(CONTROLLER, "--robot-id", "1", "--seed", "4", "--policy-out", str(policy))
    group.start("c1", first + saving)
    group.start("arena", _argv(
        ARENA, "--robots", "3", "--seed", "4", "--duration", "400", "--summary",
        str(tmp_path / "arena.json"), "--ros-args", "-p", "arena.recorders:=1",
        # not below Fast DDS's 3 s heartbeat period: a sample lost at the kill is
        # repaired only after the writer's next heartbeat, and must not count
        "-p", "arena.command_timeout:=5.0",
    ))  # fmt: skip
    _wait_for(policy.exists, 60, "robot 1's first save", group)
    group.procs["c1"].send_signal(signal.SIGKILL)
    group.procs["c1"].wait()
    # restart only once the arena has given up on it (else a quick restart may
    # answer within the command timeout and no fault is counted)
    arena_log = tmp_path / "arena.log"
    _wait_for(lambda: "robot 1 sent no command" in arena_log.read_text(), 60, "the timeout")
    saved = policy.stat().st_mtime_ns
    again = _argv(CONTROLLER, "--robot-id", "1", "--seed", "4", "--policy-in", str(policy))
    group.start("c1_again", [*again, "--policy-out", str(policy), *saving])
    assert group.wait("arena", timeout=120) == 0, (tmp_path / "arena.log").read_text()
    group.stop_all(10.0)
    summary = json.loads((tmp_path / "arena.json").read_text())
    assert summary["ticks"] == 4000 and summary["stopped"] == "duration reached"
    faults = summary["faults_per_robot"]
    # A restarted controller first works through the observations queued for it
    # while absent, answering old ticks ("late"): it may time out once more
    # before it has caught up (docs/ros.md, "Faults").
    assert faults["1"]["timeout"] >= 1 and faults["1"]["absent_tick"] > 0
    assert "0" not in faults and "2" not in faults, faults
    assert summary["absent"] == [], "robot 1 did not rejoin"
    assert summary["duplicated"] == [], "the restarted controller was taken for a duplicate"
    assert policy.stat().st_mtime_ns > saved, "the restarted controller did not save"
    run = read_run(tmp_path / "bag", robots=3)
    assert not np.isnan(run.pose).any()
    for robot in (0, 2):
        np.testing.assert_array_equal(run.command_ticks[robot], np.arange(4000))
    ticks = np.unique(run.command_ticks[1])
    gaps = np.flatnonzero(np.diff(ticks) > 1)
    assert len(gaps) == 1, "the bag should show exactly one gap in robot 1's commands"
    assert ticks[0] == 0 and ticks[-1] == 3999
    stages = run.decisions[1].stage
    assert (np.diff(stages) >= 0).all(), "stage numbers restarted: saved state not resumed"


def test_every_controller_stalled_at_once_is_waited_for_again_once_it_answers(
    group: Group, tmp_path: Path
) -> None:
    # All controllers frozen past the timeout: every robot is absent and the
    # world steps without waiting. Once they run again they must be waited
    # for again (lockstep restored), not time out anew at every late answer.
    group.start("recorder", _argv(RECORDER, "--out", str(tmp_path / "bag"), "--robots", "3"))
    for robot in range(3):
        group.start(f"c{robot}", _argv(CONTROLLER, "--robot-id", str(robot), "--seed", "5"))
    group.start("arena", _argv(
        ARENA, "--robots", "3", "--seed", "5", "--duration", "300", "--summary",
        str(tmp_path / "arena.json"), "--ros-args", "-p", "arena.recorders:=1",
        "-p", "arena.command_timeout:=1.0",
    ))  # fmt: skip
    arena_log = tmp_path / "arena.log"
    _wait_for(lambda: "t = 30 of" in arena_log.read_text(), 60, "the run to be underway", group)
    for robot in range(3):
        group.procs[f"c{robot}"].send_signal(signal.SIGSTOP)
    timed_out = [f"robot {robot} sent no command" for robot in range(3)]
    _wait_for(lambda: all(t in arena_log.read_text() for t in timed_out), 60, "the timeouts")
    for robot in range(3):
        group.procs[f"c{robot}"].send_signal(signal.SIGCONT)
    assert group.wait("arena", timeout=120) == 0, arena_log.read_text()
    group.stop_all(10.0)
    summary = json.loads((tmp_path / "arena.json").read_text())
    assert summary["ticks"] == 3000 and summary["absent"] == [], summary
    faults = summary["faults_per_robot"]
    for robot in range(3):
        # one timeout for the stall; a few more while DDS repairs what the frozen
        # reader missed (a reliable writer heartbeats every 3 s in Fast DDS);
        # before the fix, every late answer was one: thousands
        assert 1 <= faults[str(robot)]["timeout"] <= 5, faults
    run = read_run(tmp_path / "bag", robots=3)
    for robot in range(3):
        # the stall came at t = 30-40 s; from t = 100 s on, every tick is answered
        missing = np.setdiff1d(np.arange(1000, 3000), run.command_ticks[robot])
        assert missing.size == 0, f"robot {robot}: no command for ticks {missing}"


class _Rogue:
    """Answers robot 1's observations with every kind of bad command, then a good one.

    Also sends two commands per tick for robot 0, which has a controller of its
    own, from a sender that never announced itself (issue 25: that once stopped
    the run as "duplicate controller").
    """

    SENDER = 0x5EED
    STRAY = 0xBAD

    def __init__(self) -> None:
        from outside import Announcement
        from rclpy.node import Node
        from swarm_msgs.msg import RobotCommand, RobotObservation

        from swarm_contracts.ros import topics

        self.node = Node("rogue", namespace="/robot_1")
        self.make = RobotCommand
        self.pub = self.node.create_publisher(RobotCommand, "command", topics.LOCKSTEP)
        self.node.create_subscription(
            RobotObservation, "observation", self.answer, topics.LOCKSTEP
        )
        self.announcement = Announcement(self.node, 1, self.SENDER, ["/robot_1/command"])
        self.stray = self.node.create_publisher(RobotCommand, "/robot_0/command", topics.LOCKSTEP)

    def _send(self, tick: int, linear=0.05, angular=0.0, robot=1, led=1, sender=SENDER) -> None:
        msg = self.make(tick=tick, robot_id=robot, led_state=led, sender=sender)
        msg.twist.linear.x, msg.twist.angular.z = linear, angular
        self.pub.publish(msg)

    def answer(self, obs) -> None:
        tick = obs.tick
        self._send(tick, linear=math.nan)
        self._send(tick, angular=math.inf)
        self._send(tick + 1000)  # a tick that does not exist yet
        self._send(tick, robot=0)
        self._send(tick, led=200)
        self._send(tick, sender=0)  # no sender: dropped (it would hide a duplicate)
        self._send(tick, linear=7.0)  # over-speed: clamped, and used
        for _ in range(2):
            stray = self.make(tick=tick, robot_id=0, led_state=1, sender=self.STRAY)
            stray.twist.linear.x = 0.2
            self.stray.publish(stray)


def test_malformed_commands_are_counted_not_fatal(group: Group, tmp_path: Path) -> None:
    import rclpy

    from swarm_contracts.ros import runtime

    rclpy.init()
    try:
        rogue = _Rogue()
        executor = runtime.make_executor()
        executor.add_node(rogue.node)
        group.start("c0", _argv(CONTROLLER, "--robot-id", "0"))
        group.start("arena", _argv(
            ARENA, "--robots", "2", "--duration", "5", "--summary", str(tmp_path / "a.json"),
        ))  # fmt: skip
        while group.procs["arena"].poll() is None:
            executor.spin_once(timeout_sec=0.05)
        executor.shutdown()
        rogue.node.destroy_node()
    finally:
        rclpy.shutdown()
    assert group.procs["arena"].returncode == 0, (tmp_path / "arena.log").read_text()
    summary = json.loads((tmp_path / "a.json").read_text())
    assert summary["ticks"] == 50
    rogue_faults = summary["faults_per_robot"]["1"]
    for reason in ("not_finite", "wrong_robot", "bad_led", "clamped_linear", "no_sender"):
        assert rogue_faults[reason] >= 50, (reason, rogue_faults)
    assert rogue_faults["not_finite"] >= 100
    assert "timeout" not in rogue_faults  # its clamped command counted as an answer
    # robot 0's own controller drove it; the stray sender's commands were only counted
    assert set(summary["faults_per_robot"]["0"]) == {"unannounced_sender"}, summary
    assert summary["faults_per_robot"]["0"]["unannounced_sender"] >= 50
    assert summary["duplicated"] == [] and summary["stopped"] != "duplicate controller"


def test_missing_controller_is_named_at_start_up(group: Group, tmp_path: Path) -> None:
    group.start("c", _argv(CONTROLLER, "--robots", "0-1"))
    group.start("arena", _argv(
        ARENA, "--robots", "3", "--ros-args", "-p", "arena.startup_timeout:=4.0",
    ))  # fmt: skip
    assert group.wait("arena", timeout=120) == 2
    log = (tmp_path / "arena.log").read_text()
    assert "no controller matched for robots 2 after 4 s" in log, log


def test_duplicate_robot_id_is_refused(group: Group, tmp_path: Path) -> None:
    import rclpy
    from rclpy.node import Node

    group.start("first", _argv(CONTROLLER, "--robot-id", "0"))
    group.start("second", _argv(CONTROLLER, "--robot-id", "0"))
    rclpy.init()
    try:  # start the arena only once both are visible, so the check is not a race
        probe = Node("probe")
        deadline = time.monotonic() + 60
        while probe.count_publishers("/robot_0/command") < 2:
            assert time.monotonic() < deadline, "the two controllers never appeared"
            rclpy.spin_once(probe, timeout_sec=0.1)
        probe.destroy_node()
    finally:
        rclpy.shutdown()
    group.start("arena", _argv(ARENA, "--robots", "1"))
    assert group.wait("arena", timeout=120) == 2
    log = (tmp_path / "arena.log").read_text()
    # refused at start-up when both announcements came in before tick 0, else
    # by their commands at once (docs/ros.md, "Start-up: the handshake")
    refused = ("more than one controller announced itself for robots 0", "more than one "
               "controller publishes commands for robots 0")  # fmt: skip
    assert any(line in log for line in refused), log


def test_sigterm_stops_a_controller_cleanly(group: Group, tmp_path: Path) -> None:
    policy = tmp_path / "p.npz"
    group.start("c", _argv(CONTROLLER, "--robot-id", "0", "--policy-out", str(policy)))
    _wait_for(lambda: "ready" in (tmp_path / "c.log").read_text(), 60, "the controller")
    group.procs["c"].send_signal(signal.SIGTERM)
    assert group.wait("c") == 0
    assert policy.is_file(), "no learner state saved at exit"
    assert os.path.getsize(policy) > 0


def test_sigterm_saves_a_hosted_batch_once_for_all_its_robots(
    group: Group, tmp_path: Path
) -> None:
    from swarm_rl.persistence import read

    pattern = str(tmp_path / "p_{robot}.npz")
    group.start("c", _argv(CONTROLLER, "--robots", "0-2", "--policy-out", pattern))
    _wait_for(lambda: "ready" in (tmp_path / "c.log").read_text(), 60, "the controllers")
    group.procs["c"].send_signal(signal.SIGTERM)
    assert group.wait("c") == 0
    saved = sorted(path.name for path in tmp_path.glob("p_*"))
    assert saved == ["p_0-2.npz"], saved  # one file, no partial one left behind
    header, _ = read(tmp_path / "p_0-2.npz")
    assert header["robots"] == 3 and header["robot_ids"] == [0, 1, 2]


def test_realtime_mode_ticks_on_the_wall_clock(group: Group, tmp_path: Path) -> None:
    group.start("c", _argv(CONTROLLER, "--robots", "0-1"))
    group.start("arena", _argv(
        ARENA, "--robots", "2", "--mode", "realtime", "--duration", "2",
        "--summary", str(tmp_path / "a.json"),
    ))  # fmt: skip
    assert group.wait("arena", timeout=120) == 0, (tmp_path / "arena.log").read_text()
    summary = json.loads((tmp_path / "a.json").read_text())
    assert summary["mode"] == "realtime" and summary["ticks"] == 20
    # 20 ticks of 0.1 s each cannot take less than about 2 s of wall time
    assert summary["wall_seconds"] >= 1.9
