"""The arena's run loop (`LockstepRun`) driven by a fake transport and a fake clock: no DDS.

The fake plays the controllers: when a tick's observations go out (or one
is re-sent) it queues each robot's answer at the wall time its `plan` says,
and `spin(t)` hands over the first answer due within t seconds, moving the
fake clock to it, or lets t seconds pass (as ``spin_once`` does).
"""

from __future__ import annotations

import math
import types
from collections.abc import Callable

import numpy as np
from swarm_msgs.msg import RobotCommand

from sim_world.ros import conversions as conv
from sim_world.ros import lockstep
from sim_world.ros import lockstep_run as lr
from swarm_contracts.ros.settings import ArenaNodeConfig

LIMITS = conv.CommandLimits(max_linear=0.25, max_angular=math.pi)
DT = 0.1

Plan = Callable[[int, int], list[tuple[float, int]]]
"""(robot, tick) -> the answers it sends: (delay after the observation, s; sender)."""


def prompt(robot: int, tick: int) -> list[tuple[float, int]]:
    """Every robot answers once, 10 ms after its observation, as sender robot + 1."""
    return [(0.01, robot + 1)]


class Stop:
    """`runtime.StopFlag` without its signal handlers (and without rclpy)."""

    def __init__(self) -> None:
        self.reason = ""

    def __bool__(self) -> bool:
        return bool(self.reason)

    def set(self, reason: str) -> None:
        self.reason = self.reason or reason


class FakeWorld:
    """N robots that never move; robot 0 delivers a puck every third tick."""

    def __init__(self, robots: int, clock: Callable[[], float]) -> None:
        self.robots, self.clock, self.tick = robots, clock, 0
        self.steps: list[tuple[float, np.ndarray]] = []  # (wall time, linear (N,))
        self.pucks = np.zeros((0, 2))

    def _observation(self) -> types.SimpleNamespace:
        pose = np.zeros((self.robots, 3))
        return types.SimpleNamespace(tick=self.tick, time=self.tick * DT, pose=pose)

    def reset(self, *, seed: int) -> tuple[types.SimpleNamespace, dict]:
        self.tick = 0
        return self._observation(), {}

    def step(self, command) -> tuple[types.SimpleNamespace, types.SimpleNamespace]:
        self.steps.append((self.clock(), command.linear.copy()))
        delivered = np.zeros(self.robots, bool)
        delivered[0] = self.tick % 3 == 2
        self.tick += 1
        return self._observation(), types.SimpleNamespace(delivered=delivered)


class FakeTransport:
    """The arena node's part, with a fake clock; records what was published, in order."""

    def __init__(self, plan: Plan = prompt) -> None:
        self.clock, self.plan = 0.0, plan
        self.queue: list[tuple[float, int, RobotCommand]] = []  # (arrival, robot, msg)
        self.log: list[tuple[str, object]] = []
        self.run: lr.LockstepRun | None = None
        self.tick = -1
        self.lost = ""  # what recorder_lost reports
        self.on_spin: Callable[[], None] = lambda: None
        self.standard_delay = 0.0  # wall s a publish of the standard topics blocks

    def now(self) -> float:
        return self.clock

    def spin(self, timeout: float) -> None:
        self.on_spin()
        due = [entry for entry in self.queue if entry[0] <= self.clock + timeout]
        if not due:
            self.clock += timeout
            return
        first = min(due, key=lambda entry: entry[0])
        self.queue.remove(first)
        self.clock = max(self.clock, first[0])
        self.run.offer(first[1], first[2])

    def _answer(self, robot: int) -> None:
        for delay, sender in self.plan(robot, self.tick):
            msg = RobotCommand(tick=self.tick, robot_id=robot, led_state=1, sender=sender)
            msg.twist.linear.x = 0.01 * (robot + 1)
            self.queue.append((self.clock + delay, robot, msg))

    def publish_observations(self, observation) -> None:
        self.tick = int(observation.tick)
        self.log.append(("observations", self.tick))
        for robot in range(self.run.robots):
            self._answer(robot)

    def resend(self, robot: int) -> None:
        self.log.append(("resend", (self.tick, robot)))
        self._answer(robot)

    def publish_standard(self, observation) -> None:
        self.log.append(("standard", int(observation.tick)))
        self.clock += self.standard_delay

    def publish_events(self, stepped: lr.SteppedTick) -> None:
        self.log.append(("events", (stepped.tick, stepped.delivered_total)))

    def publish_markers(self, stepped: lr.SteppedTick) -> None:
        self.log.append(("markers", stepped.tick))

    def publish_status(self, status: dict, sim_time: float) -> None:
        self.log.append(("status", status))

    def recorder_lost(self, now: float) -> str:
        return self.lost

    def published(self, kind: str) -> list:
        return [what for name, what in self.log if name == kind]


def _run(
    robots: int = 3, plan: Plan = prompt, ticks: int = 10, **settings
) -> tuple[lr.LockstepRun, FakeTransport, FakeWorld]:
    """A run of `ticks` ticks (arena.duration), command timeout 2 s, resends every 0.5 s."""
    given = {"command_timeout": 2.0, "resend_period": 0.5, "duration": ticks * DT}
    transport = FakeTransport(plan)
    world = FakeWorld(robots, transport.now)
    config = ArenaNodeConfig(**(given | settings))
    run = lr.LockstepRun(world, config, transport, robots=robots, seed=0, dt=DT, limits=LIMITS,
                         run_id=0xABC)  # fmt: skip
    transport.run = run
    return run, transport, world


def test_every_tick_steps_once_all_answered_and_the_run_ends_at_its_duration() -> None:
    run, transport, world = _run()
    summary = run.run(Stop())
    assert summary["stopped"] == lr.DURATION and summary["ticks"] == 10
    assert summary["faults"] == {} and summary["absent"] == [] and summary["run"].endswith("abc")
    assert len(world.steps) == 10
    for k, (when, linear) in enumerate(world.steps):  # each step as soon as the last answer is in
        assert math.isclose(when, 0.01 * (k + 1)), (k, when)
        np.testing.assert_allclose(linear, [0.01, 0.02, 0.03])
    # tick k's events go out after tick k+1's observations (the robots think meanwhile)
    events = transport.log.index(("events", (0, 0)))
    assert transport.log.index(("observations", 1)) < events < transport.log.index(("standard", 1))
    assert transport.published("events")[-1] == (9, 3) == (9, summary["delivered_total"])
    final = transport.published("status")[-1]
    assert final["final"] and final["ticks"] == 10 and math.isclose(final["time"], 1.0)
    assert transport.published("resend") == []


def test_a_slow_robot_gets_its_observation_again_and_its_second_answer_counts_late() -> None:
    def slow(robot: int, tick: int) -> list[tuple[float, int]]:
        return [(0.7 if robot == 1 and tick == 0 else 0.01, robot + 1)]

    run, transport, world = _run(plan=slow, ticks=60)
    summary = run.run(Stop())
    assert transport.published("resend") == [(0, 1)]  # after 0.5 s, once, to the slow one only
    assert math.isclose(world.steps[0][0], 0.7)  # the first answer, not the re-sent one's
    assert summary["faults"] == {lockstep.LATE: 1} and summary["absent"] == []


def test_a_silent_robot_times_out_is_absent_then_rejoins_and_is_waited_for_again() -> None:
    def silent_until_tick_2(robot: int, tick: int) -> list[tuple[float, int]]:
        if robot == 2:
            return [] if tick < 2 else [(0.01, 3)]
        return [(0.05, robot + 1)]

    run, transport, world = _run(plan=silent_until_tick_2, ticks=5)
    summary = run.run(Stop())
    # tick 0: re-sent three times, then the timeout: a zero command, and absent
    assert transport.published("resend") == [(0, 2)] * 3
    assert math.isclose(world.steps[0][0], 2.0)
    assert world.steps[0][1][2] == 0.0
    # tick 1: not waited for (a zero command, counted); tick 2: its answer is in first and used
    assert math.isclose(world.steps[1][0] - world.steps[0][0], 0.05)
    assert world.steps[1][1][2] == 0.0 and world.steps[2][1][2] == 0.03
    assert summary["faults_per_robot"] == {"2": {lockstep.TIMEOUT: 1, lockstep.ABSENT: 1}}
    assert summary["absent"] == [] and run.collector.waiting_for() == []


def test_a_robot_back_with_the_world_stepping_is_waited_for_from_the_next_tick() -> None:
    # robot 1 is absent; its answer to tick 3 comes while robot 0's is the last awaited
    def late(robot: int, tick: int) -> list[tuple[float, int]]:
        if robot == 1:
            return [] if tick < 3 else [(0.02, 2)]
        return [(0.02, 1)]

    run, _, world = _run(robots=2, plan=late, ticks=6)
    summary = run.run(Stop())
    assert summary["faults_per_robot"]["1"][lockstep.TIMEOUT] == 1  # once, at tick 0
    assert summary["absent"] == [] and all(linear[1] == 0.02 for _, linear in world.steps[3:])


def test_two_controllers_for_one_robot_stop_the_run_with_a_final_status() -> None:
    def twice(robot: int, tick: int) -> list[tuple[float, int]]:
        return [(0.01, 1), (0.02, 99)] if robot == 0 else [(0.03, robot + 1)]

    run, transport, world = _run(plan=twice)
    summary = run.run(Stop())
    assert summary["stopped"] == lr.DUPLICATED and summary["duplicated"] == [0]
    assert summary["ticks"] == 0 and world.steps == []
    assert transport.published("status")[-1]["final"] is True


def test_a_lost_recorder_stops_the_run_and_the_last_stepped_tick_is_still_reported() -> None:
    run, transport, _ = _run()
    transport.on_spin = lambda: setattr(transport, "lost", "x died" if transport.tick == 4 else "")
    summary = run.run(Stop())
    assert summary["stopped"] == lr.RECORDER_LOST and summary["ticks"] == 4
    assert transport.published("events")[-1][0] == 3  # the tick stepped before the stop


def test_a_stop_signal_while_waiting_ends_the_run() -> None:
    stop = Stop()
    run, transport, _ = _run(plan=lambda robot, tick: [] if tick == 2 else prompt(robot, tick))
    transport.on_spin = lambda: stop.set("SIGTERM") if transport.clock > 1.0 else None
    summary = run.run(stop)
    assert summary["stopped"] == "SIGTERM" and summary["ticks"] == 2
    assert summary["faults"] == {}  # stopped before the timeout: nobody blamed


def test_answers_queued_while_the_arena_was_held_up_are_no_timeout() -> None:
    # The arena itself stalled past the deadline (here: a publish blocked for
    # 5 s after the observations went out) while every answer sat in its queue:
    # nobody is late.
    run, transport, world = _run(ticks=2)
    transport.standard_delay = 5.0
    summary = run.run(Stop())
    assert summary["faults"] == {} and summary["absent"] == []
    np.testing.assert_allclose(world.steps[0][1], [0.01, 0.02, 0.03])


def test_every_robot_absent_still_hears_their_answers() -> None:
    # All stalled at tick 0; from tick 2 on they answer within the tick but
    # after the world has moved on (no one is waited for): taken anyway, so
    # they are waited for again.
    def stalled(robot: int, tick: int) -> list[tuple[float, int]]:
        return [] if tick < 2 else [(0.0, robot + 1)]

    run, _, world = _run(plan=stalled, ticks=6)
    summary = run.run(Stop())
    assert summary["absent"] == []
    np.testing.assert_allclose(world.steps[-1][1], [0.01, 0.02, 0.03])


def test_realtime_ticks_on_the_wall_clock_whatever_arrives() -> None:
    def once(robot: int, tick: int) -> list[tuple[float, int]]:
        return [(0.01, 1)] if tick == 0 else []

    run, _, world = _run(robots=1, plan=once, ticks=30, mode="realtime", command_timeout=1.0)
    summary = run.run(Stop())
    assert summary["ticks"] == 30
    for k, (when, _) in enumerate(world.steps):
        assert math.isclose(when, (k + 1) * DT), (k, when)
    used = [linear[0] for _, linear in world.steps]
    assert used[:10] == [0.01] * 10 and used[10:] == [0.0] * 20  # then older than the timeout
    assert summary["faults"][lockstep.STALE] == 1


def test_markers_status_and_commands_without_sender() -> None:
    run, transport, _ = _run(ticks=25, marker_period=1.0, status_period=0.5)
    msg = RobotCommand(tick=0, robot_id=0, sender=0)
    run.offer(0, msg)
    run.offer(1, RobotCommand(tick=0, robot_id=1, sender=5), lr.REFUSED)
    summary = run.run(Stop())
    assert transport.published("markers") == [0, 10, 20]  # every simulated second
    assert len(transport.published("status")) == 5 + 1  # every 0.5 s from the first tick, final
    assert summary["faults"] == {lr.NO_SENDER: 1, lr.REFUSED: 1}


def test_commands_of_an_unannounced_sender_are_counted_never_a_second_controller() -> None:
    # issue 25: two stray commands on /robot_1/command stopped a run as "duplicate controller"
    run, _, _ = _run(ticks=5)
    for tick in (0, 0, 1):
        run.offer(1, RobotCommand(tick=tick, robot_id=1, sender=77), lr.UNANNOUNCED)
    summary = run.run(Stop())
    assert summary["stopped"] != lr.DUPLICATED and summary["duplicated"] == []
    assert summary["faults"] == {lr.UNANNOUNCED: 3}
    assert summary["ticks"] == 5
