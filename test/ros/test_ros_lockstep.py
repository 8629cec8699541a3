"""The arena's command collector: lockstep waits, timeouts, absence, rejoining, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from swarm_msgs.msg import RobotCommand

from sim_world.ros import conversions as conv
from sim_world.ros import lockstep
from sim_world.ros.lockstep import CommandCollector

LIMITS = conv.CommandLimits(max_linear=0.25, max_angular=math.pi)


def _msg(robot: int, tick: int, linear: float = 0.1, angular: float = 0.0) -> RobotCommand:
    msg = RobotCommand(tick=tick, robot_id=robot, led_state=1)
    msg.twist.linear.x, msg.twist.angular.z = linear, angular
    return msg


def _collector(robots: int = 3, realtime: bool = False) -> CommandCollector:
    return CommandCollector(robots, LIMITS, timeout=2.0, resend=0.5, realtime=realtime)


def test_waits_for_every_robot_then_takes_their_commands() -> None:
    c = _collector()
    c.begin(0, now=0.0)
    c.offer(0, _msg(0, 0, 0.1), 0.01)
    c.offer(2, _msg(2, 0, 0.2), 0.01)
    assert not c.ready(0.02) and c.waiting_for() == [1]
    c.offer(1, _msg(1, 0, 0.15), 0.03)
    assert c.ready(0.03)
    linear, _, led = c.take(0.03)
    np.testing.assert_array_equal(linear, [0.1, 0.15, 0.2])
    np.testing.assert_array_equal(led, [1, 1, 1])
    assert c.counts == {}


def test_resend_is_due_after_the_resend_period_only_for_silent_robots() -> None:
    c = _collector()
    c.begin(4, now=10.0)
    c.offer(0, _msg(0, 4), 10.1)
    assert c.to_resend(10.4) == []
    assert c.to_resend(10.5) == [1, 2]
    assert c.to_resend(10.6) == []  # asked again at 10.5
    assert c.next_deadline(10.6) == pytest.approx(0.4)


def test_silent_robot_times_out_becomes_absent_and_is_not_waited_for() -> None:
    c = _collector()
    c.begin(0, now=0.0)
    c.offer(0, _msg(0, 0), 0.1)
    c.offer(1, _msg(1, 0), 0.1)
    assert not c.ready(1.9) and c.ready(2.0)
    linear, _, _ = c.take(2.0)
    assert linear[2] == 0.0 and c.absent() == [2]
    assert c.counts[(2, lockstep.TIMEOUT)] == 1
    c.begin(1, now=3.0)
    c.offer(0, _msg(0, 1), 3.01)
    c.offer(1, _msg(1, 1), 3.01)
    assert c.ready(3.01)  # no waiting for the absent robot
    c.take(3.01)
    assert c.counts[(2, lockstep.ABSENT)] == 1 and c.counts[(2, lockstep.TIMEOUT)] == 1


def test_absent_robot_rejoins_with_any_command() -> None:
    c = _collector(robots=2)
    c.begin(0, now=0.0)
    c.offer(0, _msg(0, 0), 0.0)
    c.take(5.0)
    assert c.absent() == [1]
    c.begin(1, now=6.0)
    c.offer(1, _msg(1, 0), 6.0)  # a late answer to tick 0: counted, but it is back
    assert c.absent() == [] and c.counts[(1, lockstep.LATE)] == 1
    assert c.waiting_for() == [0]  # waited for from the next tick on
    c.offer(0, _msg(0, 1), 6.1)
    c.offer(1, _msg(1, 1, linear=0.05), 6.1)
    linear, _, _ = c.take(6.1)
    assert linear[1] == 0.05  # an answer to the tick it rejoined in is used


def test_robots_rejoining_as_the_world_steps_are_waited_for_at_the_next_tick() -> None:
    # Every controller stalled once: nobody is waited for, the world steps at
    # once, and their late answers come in between ready() and take(). They
    # must not time out there (there was no deadline for them), or they are
    # absent again at once and the swarm runs uncontrolled for good.
    c = _collector(robots=2)
    c.begin(0, now=0.0)
    c.take(5.0)
    assert c.absent() == [0, 1] and c.counts[(0, lockstep.TIMEOUT)] == 1
    c.begin(1, now=5.0)
    assert c.ready(5.0)
    c.offer(0, _msg(0, 0), 5.0)
    c.offer(1, _msg(1, 0), 5.0)
    c.take(5.0)
    assert c.absent() == []
    assert c.counts[(0, lockstep.TIMEOUT)] == 1 and c.counts[(1, lockstep.TIMEOUT)] == 1
    assert c.counts[(0, lockstep.ABSENT)] == 1 and c.counts[(1, lockstep.ABSENT)] == 1
    c.begin(2, now=5.01)
    assert not c.ready(5.01) and c.waiting_for() == [0, 1]
    c.offer(0, _msg(0, 2), 5.02)
    c.offer(1, _msg(1, 2, linear=0.05), 5.02)
    assert c.ready(5.02)
    linear, _, _ = c.take(5.02)
    np.testing.assert_array_equal(linear, [0.1, 0.05])
    assert c.counts[(0, lockstep.TIMEOUT)] == 1 and c.counts[(1, lockstep.TIMEOUT)] == 1


def test_wrong_tick_and_malformed_commands_are_counted_and_replaced_by_zero() -> None:
    c = _collector(robots=2)
    c.begin(7, now=0.0)
    c.offer(0, _msg(0, 99), 0.0)  # a future tick
    c.offer(0, _msg(0, 7, linear=math.nan), 0.0)
    c.offer(1, _msg(1, 7, linear=9.0, angular=-9.0), 0.0)  # clamped, usable
    assert c.waiting_for() == [0]
    c.offer(0, _msg(0, 7, linear=0.2), 0.0)
    linear, angular, _ = c.take(0.0)
    assert linear.tolist() == [0.2, 0.25] and angular[1] == -math.pi
    assert c.totals() == {
        conv.CLAMP_ANGULAR: 1,
        conv.CLAMP_LINEAR: 1,
        conv.DROP_NOT_FINITE: 1,
        conv.DROP_WRONG_TICK: 1,
    }
    assert c.per_robot()["0"] == {conv.DROP_NOT_FINITE: 1, conv.DROP_WRONG_TICK: 1}


def test_out_of_range_robot_index_is_ignored() -> None:
    c = _collector(robots=1)
    c.begin(0, now=0.0)
    c.offer(5, _msg(5, 0), 0.0)
    assert c.waiting_for() == [0] and c.counts == {}


def test_realtime_holds_the_newest_command_until_it_is_too_old() -> None:
    c = _collector(robots=2, realtime=True)
    c.begin(0, now=0.0)
    c.offer(0, _msg(0, 0, 0.1), 0.05)
    linear, _, _ = c.take(0.1)
    assert linear.tolist() == [0.1, 0.0] and c.counts[(1, lockstep.ABSENT)] == 1
    c.begin(1, now=0.1)
    c.offer(1, _msg(1, 0, 0.2), 0.12)  # an answer to the previous tick is fine in realtime
    linear, _, _ = c.take(0.2)
    assert linear.tolist() == [0.1, 0.2]
    c.begin(30, now=3.0)
    linear, _, _ = c.take(3.0)
    assert linear.tolist() == [0.0, 0.0]
    assert c.counts[(0, lockstep.STALE)] == 1 and c.counts[(1, lockstep.STALE)] == 1


def test_two_writers_at_once_are_a_duplicate_and_a_later_writer_takes_over() -> None:
    c = _collector()
    c.begin(0, now=0.0)
    c.offer(0, _msg(0, 0, 0.1), 0.01, writer=b"first")
    c.offer(0, _msg(0, 0, 0.2), 0.02, writer=b"second")  # both running: a duplicate
    assert c.duplicated == {0}
    c.offer(1, _msg(1, 0), 0.03, writer=b"one")
    c.offer(2, _msg(2, 0), 0.03, writer=b"two")
    linear, _, _ = c.take(0.03)
    assert linear[0] == 0.1  # the second writer's command was ignored
    # a writer heard again only after the window (a restarted controller) takes over
    later = _collector()
    later.begin(0, now=0.0)
    later.offer(0, _msg(0, 0, 0.1), 0.0, writer=b"killed")
    later.begin(1, now=5.0)
    later.offer(0, _msg(0, 1, 0.2), 5.0 + lockstep.DUPLICATE_WINDOW, writer=b"restarted")
    later.offer(0, _msg(0, 1, 0.3), 5.1 + lockstep.DUPLICATE_WINDOW, writer=b"killed")
    assert later.duplicated == {0}  # the first writer came back while the new one runs
    clean = _collector(robots=1)
    clean.begin(0, now=0.0)
    clean.offer(0, _msg(0, 0), 0.0, writer=b"old")
    clean.begin(1, now=3.0)
    clean.offer(0, _msg(0, 1, 0.2), 3.0, writer=b"new")
    assert clean.duplicated == set() and clean.take(3.0)[0][0] == 0.2


def test_a_cmd_vel_twist_drives_a_realtime_robot_while_fresh_then_the_controller_again() -> None:
    c = _collector(robots=2, realtime=True)
    c.begin(0, now=0.0)
    c.offer(0, _msg(0, 0, linear=0.05), 0.0)
    c.offer_twist(0, 0.2, 1.5, now=0.1)  # teleop: takes precedence, LED stays the controller's
    c.offer_twist(1, 9.0, 0.0, now=0.1)  # no controller: clamped, counted, used
    linear, angular, led = c.take(0.2)
    np.testing.assert_array_equal(linear, [0.2, 0.25])
    assert angular[0] == 1.5 and led.tolist() == [1, 0]
    assert c.counts[(1, conv.CLAMP_LINEAR)] == 1
    c.offer(0, _msg(0, 0, linear=0.05), 2.1)
    linear, _, _ = c.take(2.2)  # the twists are older than the timeout: the controller drives
    np.testing.assert_array_equal(linear, [0.05, 0.0])
    c.offer_twist(0, math.nan, 0.0, now=2.3)
    assert c.counts[(0, conv.DROP_NOT_FINITE)] == 1 and c.take(2.4)[0][0] == 0.05


def test_a_cmd_vel_twist_is_ignored_in_lockstep() -> None:
    c = _collector(robots=1)
    c.begin(0, now=0.0)
    c.offer_twist(0, 0.2, 0.0, now=0.0)
    c.offer(0, _msg(0, 0, linear=0.05), 0.0)
    assert c.take(0.1)[0][0] == 0.05
