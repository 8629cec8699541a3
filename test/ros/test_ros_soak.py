"""Soak: a 36-robot swarm, one process per robot, survives 10+ simulated minutes of faults.

While the launcher runs the swarm, a fault script kills and restarts
controllers (one of them twice), freezes one with SIGSTOP for longer than
the command timeout, floods one robot's command topic with commands that
carry no sender, and finally sends the launcher SIGTERM. Afterwards nothing
the launcher or the script started is still running, the bag is readable
and its message counts agree with the arena's counters, every fault is
counted for its robot and for no other, and every process that lived
through the run holds its memory within 10 % of what it held after the
first simulated minute.

Marked slow (about 5 min of wall time on 2 cores): CI runs it.
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from proctree import alive, command_line, descendants, rss_kib

from swarm_contracts.ros import lifeline
from swarm_harness.bag.reader import read_run
from swarm_rl.ros.processes import Group, child_environment

pytestmark = [pytest.mark.ros, pytest.mark.slow]
ROOT = Path(__file__).resolve().parents[2]
ROBOTS = 36
DURATION = 700.0  # simulated s; progress is logged every 70 s, SIGTERM comes after 630
FLOOD = 1000  # commands with sender 0, all to be counted and recorded
FLOOD_TICK = 10**9  # the tick they carry: none of a real controller's
STALL = 8.0  # wall s of SIGSTOP, above the 5 s command timeout


class Soak:
    """The launcher's run and the fault script's own processes."""

    def __init__(self, out: Path, group: Group) -> None:
        self.out = out
        self.group = group
        self.arena_log = out / "logs" / "arena.log"
        argv = [
            sys.executable, "-m", "launch_scripts.swarm", "--robots", str(ROBOTS),
            "--duration", str(DURATION), "--out", str(out), "--quiet",
            "--policy-out", str(out.parent / "policy" / "robot_{robot}.npz"),
        ]  # fmt: skip
        (out.parent / "policy").mkdir()
        self.launcher = subprocess.Popen(
            # the launcher stops its swarm if pytest itself is killed (CI cancelled)
            argv, cwd=ROOT, env=lifeline.child_environment(child_environment()),
            start_new_session=True,
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        )  # fmt: skip
        self.started: dict[int, str] = {}
        self.restarts = 0

    def log(self) -> str:
        return self.arena_log.read_text() if self.arena_log.is_file() else ""

    def wait_for(self, predicate, timeout: float, what: str) -> None:
        # Polls the arena's log and /proc: the test has nothing else to wait on.
        deadline = time.monotonic() + timeout
        while not predicate():
            if self.launcher.poll() is not None:
                output = self.launcher.communicate()[0]
                raise AssertionError(f"the launcher ended while waiting for {what}:\n{output}")
            if time.monotonic() > deadline:
                raise AssertionError(f"timed out after {timeout} s waiting for {what}")
            time.sleep(0.2)

    def wait_until(self, sim_time: int, timeout: float = 300.0) -> None:
        """Until the arena has logged simulated time `sim_time` s."""
        line = f"t = {sim_time} of {DURATION:g} s simulated"
        self.wait_for(lambda: line in self.log(), timeout, line)

    def processes(self) -> dict[int, str]:
        """Every process now below the test: the launcher's and the restarted controllers."""
        self.started.update(descendants(self.launcher.pid))
        return descendants(os.getpid())

    def controller(self, robot: int) -> int:
        """The PID of the process running robot `robot`'s controller now."""
        for pid in self.processes():
            argv = command_line(pid)
            ours = len(argv) > 1 and argv[1].endswith("/controller") and "--robots" in argv
            if ours and argv[argv.index("--robots") + 1] == str(robot):
                return pid
        raise AssertionError(f"no controller process for robot {robot}")

    def kill_and_restart(self, robot: int) -> None:
        """SIGKILL robot's controller; once the arena gave up on it, start it from its save."""
        pid = self.controller(robot)
        argv = command_line(pid)
        timeouts = self.log().count(f"robot {robot} sent no command")
        os.kill(pid, signal.SIGKILL)
        self.wait_for(
            lambda: self.log().count(f"robot {robot} sent no command") > timeouts, 120,
            f"the arena to time robot {robot} out",
        )  # fmt: skip
        policy = self.out.parent / "policy" / f"robot_{robot}.npz"
        assert policy.is_file(), f"robot {robot} never saved its learner state"
        if "--policy-in" not in argv:
            argv += ["--policy-in", str(policy)]
        self.restarts += 1
        self.group.start(f"controller_{robot}_again{self.restarts}", argv)


def _flood(robot: int) -> None:
    """Publish FLOOD commands without a sender on robot's command topic, then wait for acks."""
    import rclpy
    from swarm_msgs.msg import RobotCommand

    from swarm_contracts.ros import topics

    rclpy.init()
    try:
        node = rclpy.create_node("flood")
        pub = node.create_publisher(RobotCommand, f"/robot_{robot}/command", topics.LOCKSTEP)
        deadline = time.monotonic() + 60
        while pub.get_subscription_count() < 2:  # the arena and the recorder
            assert time.monotonic() < deadline, "the flood found no readers"
            rclpy.spin_once(node, timeout_sec=0.1)
        msg = RobotCommand(tick=FLOOD_TICK, robot_id=robot, led_state=0, sender=0)
        # Bursts of 100 (the topic's reliable KEEP_LAST histories hold 500),
        # each acknowledged by both readers, then 0.2 s for them to take it in:
        # a burst beyond a history overwrites samples not yet taken, and then
        # neither the arena nor the bag could count them all (seen once: 500
        # of 1,000). Still 500 commands a second on a 10 Hz topic.
        for _ in range(FLOOD // 100):
            for _msg in range(100):
                pub.publish(msg)
            assert pub.wait_for_all_acked(rclpy.duration.Duration(seconds=30))
            time.sleep(0.2)  # pacing the load generator, not waiting for a state
        node.destroy_node()
    finally:
        rclpy.shutdown()


@pytest.fixture
def soak(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setenv("ROS_DOMAIN_ID", "77")  # apart from other tests' lingering writers
    (tmp_path / "restarted").mkdir()
    group = Group(tmp_path / "restarted", child_environment())
    run = Soak(tmp_path / "run", group)
    yield run
    run.processes()
    for pid in alive(run.started):  # a failed test must not leave a swarm behind
        os.kill(pid, signal.SIGKILL)
    group.kill_all()
    if run.launcher.poll() is None:
        run.launcher.kill()


def test_a_36_robot_swarm_survives_ten_minutes_of_faults(soak: Soak) -> None:
    pick = random.Random(16)  # the fault script's choices: reproducible
    killed, stalled, flooded = pick.sample(range(ROBOTS), 3)
    soak.wait_until(70)
    baseline = {pid: rss_kib(pid) for pid in soak.processes()}
    names = {pid: " ".join(Path(part).name for part in command_line(pid)[:4]) for pid in baseline}
    soak.wait_until(140)
    soak.kill_and_restart(killed)
    soak.wait_until(210)
    soak.kill_and_restart(killed)  # the restarted one, killed again
    soak.wait_until(280)
    frozen = soak.controller(stalled)
    timeouts = soak.log().count(f"robot {stalled} sent no command")
    os.kill(frozen, signal.SIGSTOP)
    time.sleep(STALL)
    os.kill(frozen, signal.SIGCONT)
    assert soak.log().count(f"robot {stalled} sent no command") > timeouts, soak.log()
    soak.wait_until(350)
    _flood(flooded)
    soak.wait_until(630, timeout=600)
    final = {pid: rss_kib(pid) for pid in soak.processes()}
    soak.launcher.send_signal(signal.SIGTERM)
    output = soak.launcher.communicate(timeout=120)[0]
    assert soak.launcher.returncode == 128 + signal.SIGTERM, output
    assert "Traceback" not in output, output

    # no orphans: what the launcher started is gone; the script's own restarts
    # keep waiting for a new arena (docs/ros.md) and stop cleanly when told
    assert alive(soak.started) == [], output
    living = [name for name, proc in soak.group.procs.items() if proc.poll() is None]
    assert living == [f"controller_{killed}_again2"], soak.group.exit_codes()
    soak.group.stop_all(30.0)
    assert soak.group.exit_codes()[living[0]] == 0, soak.group.exit_codes()

    summary = json.loads((soak.out / "arena_summary.json").read_text())
    assert summary["stopped"] == "SIGINT" and summary["time"] >= 630, summary
    ticks = summary["ticks"]
    faults = summary["faults_per_robot"]
    faulted = {str(killed), str(stalled), str(flooded)}
    # the others' only count may be `late`: an answer to a tick already stepped, i.e. a
    # resent observation answered twice, when a load spike (a restarted controller
    # loading its kernels on 2 cores) held every answer past resend_period; harmless
    others = {robot: counts for robot, counts in faults.items() if robot not in faulted}
    assert all(set(counts) <= {"late"} for counts in others.values()), faults
    assert set(faults) & faulted == faulted, faults
    assert faults[str(killed)]["timeout"] >= 2 and faults[str(killed)]["absent_tick"] > 0
    assert faults[str(stalled)]["timeout"] >= 1, faults
    assert faults[str(flooded)]["no_sender"] == FLOOD, faults
    assert summary["absent"] == [] and summary["duplicated"] == [], summary

    # the bag, read back, agrees with the arena's counters
    bag = json.loads((soak.out / "summary.json").read_text())
    counts = {topic: entry["count"] for topic, entry in bag["topics"].items()}
    # a stop between publishing tick T's observation and stepping it leaves
    # that one observation (and its /clock) in the bag, unstepped
    run = read_run(soak.out / "bag", robots=ROBOTS)
    assert len(run.ticks) in (ticks, ticks + 1), (len(run.ticks), ticks)
    assert counts["/clock"] == len(run.ticks) and counts["/world/events"] == ticks, counts
    assert bag["delivered"] == summary["delivered_total"], (bag["delivered"], summary)
    assert not np.isnan(run.pose).any()
    for robot in range(ROBOTS):
        commands = run.command_ticks[robot]
        flood = int(np.count_nonzero(commands == FLOOD_TICK))
        assert flood == (FLOOD if robot == flooded else 0), (robot, flood)
        answered = np.unique(commands[commands < ticks])
        if robot == killed:
            assert len(np.flatnonzero(np.diff(answered) > 1)) == 2, "two gaps: two kills"
        else:  # the stalled robot too: it answered its late ticks once it ran again
            np.testing.assert_array_equal(answered, np.arange(ticks), err_msg=f"robot {robot}")
        assert counts[f"/robot_{robot}/observation"] >= len(run.ticks)

    # memory: every process that lived through the run, within 10 % of its
    # value after the first simulated minute
    grown = {
        f"{pid} {names[pid]}": (baseline[pid], final[pid])
        for pid in baseline
        if final.get(pid) and final[pid] > 1.10 * baseline[pid]
    }
    assert len(set(baseline) & set(final)) >= ROBOTS, "too few processes lived through the run"
    assert not grown, f"memory grew by more than 10 % (KiB after 70 s, at 630 s): {grown}"
