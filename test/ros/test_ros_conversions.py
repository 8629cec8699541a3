"""Conversions between the cores' arrays and the ROS messages (no DDS: messages only)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from swarm_msgs.msg import DecisionRecord, RobotCommand, RobotObservation, WorldEvents

from sim_world.ros import conversions as world_side
from swarm_contracts.ros import stamps
from swarm_contracts.types import Event, Events, Observation
from swarm_rl.records import DecisionRecord as DecisionRow
from swarm_rl.ros import conversions as robot_side

GEOMETRY = world_side.ScanGeometry(range_min=0.07, range_max=0.255)
LIMITS = world_side.CommandLimits(max_linear=0.25, max_angular=math.pi)
DT = 0.1


def _observation(rows: int, tick: int = 37) -> Observation:
    rng = np.random.default_rng(5)
    ranges = rng.uniform(0.0, 0.255, (rows, 8)).astype(np.float32).astype(float)
    ranges[:, 3] = np.inf
    kinds = rng.integers(0, 3, (rows, 8)).astype(np.uint8)
    heading = rng.uniform(-math.pi, math.pi, (rows, 8)).astype(np.float32).astype(float)
    heading[kinds != 1] = np.nan
    state = np.where(kinds == 1, rng.integers(0, 4, (rows, 8)), 0).astype(np.uint8)
    pose = np.column_stack([rng.uniform(0, 1.2, (rows, 2)), rng.uniform(-3, 3, rows)])
    carrying = rng.random(rows) < 0.5
    return Observation(tick, tick * DT, ranges, kinds, heading, state, pose, carrying)


def _through_cdr(msg):
    return deserialize_message(serialize_message(msg), type(msg))


@pytest.mark.parametrize("row", [0, 2])
def test_observation_row_survives_message_and_cdr_exactly(row: int) -> None:
    world = _observation(3)
    msg = _through_cdr(world_side.observation_message(world, row, 7, GEOMETRY))
    assert msg.robot_id == 7 and msg.tick == 37
    assert msg.header.frame_id == "robot_7/base_link"
    assert msg.scan.range_max == pytest.approx(0.255) and len(msg.scan.ranges) == 8
    back = robot_side.observation_from_message(msg, DT)
    assert back.tick == world.tick and back.time == world.time
    for name in ("ranges", "kinds", "neighbour_heading", "neighbour_state", "pose", "carrying"):
        got, want = getattr(back, name), getattr(world, name)[row : row + 1]
        assert got.shape == want.shape, name
        np.testing.assert_array_equal(got, want, err_msg=name)  # NaN == NaN here


def test_float64_ranges_are_rounded_to_float32_by_the_message() -> None:
    # LaserScan carries float32: a world handing out float64 readings loses
    # bits in transit (the reason the in-process comparison must hold).
    world = _observation(1)
    ranges = world.ranges.copy()
    ranges[0, 0] = 0.1
    precise = Observation(**{**world.__dict__, "ranges": ranges})
    back = robot_side.observation_from_message(
        world_side.observation_message(precise, 0, 0, GEOMETRY), DT
    )
    assert back.ranges[0, 0] == float(np.float32(0.1)) != 0.1


def _command(linear=0.1, angular=0.5, led=1, robot=2, tick=5) -> RobotCommand:
    msg = RobotCommand(tick=tick, robot_id=robot, led_state=led)
    msg.twist.linear.x, msg.twist.angular.z = linear, angular
    return msg


def test_valid_command_passes_unchanged() -> None:
    checked = world_side.check_command(_command(), 2, LIMITS)
    assert checked.usable and checked.problems == ()
    assert (checked.linear, checked.angular, checked.led) == (0.1, 0.5, 1)


@pytest.mark.parametrize(
    ("fields", "reason"),
    [
        ({"linear": math.nan}, world_side.DROP_NOT_FINITE),
        ({"angular": math.inf}, world_side.DROP_NOT_FINITE),
        ({"linear": -math.inf}, world_side.DROP_NOT_FINITE),
        ({"robot": 3}, world_side.DROP_WRONG_ROBOT),
        ({"led": 9}, world_side.DROP_BAD_LED),
    ],
)
def test_malformed_command_is_dropped_with_its_reason(fields, reason) -> None:
    checked = world_side.check_command(_command(**fields), 2, LIMITS)
    assert not checked.usable and checked.problems == (reason,)
    assert (checked.linear, checked.angular, checked.led) == (0.0, 0.0, 0)


def test_over_speed_is_clamped_keeping_the_sign() -> None:
    checked = world_side.check_command(_command(linear=-3.0, angular=50.0), 2, LIMITS)
    assert checked.usable
    assert checked.linear == -0.25 and checked.angular == pytest.approx(math.pi)
    assert set(checked.problems) == {world_side.CLAMP_LINEAR, world_side.CLAMP_ANGULAR}


def test_command_row_to_message_answers_the_observation() -> None:
    from swarm_contracts.types import Command

    obs = world_side.observation_message(_observation(2), 1, 4, GEOMETRY)
    command = Command(np.array([0.1, -0.2]), np.array([0.3, 1.5]), np.array([1, 3], np.uint8))
    msg = _through_cdr(robot_side.command_message(command, 1, 4, obs))
    assert (msg.tick, msg.robot_id, msg.led_state) == (37, 4, 3)
    assert (msg.twist.linear.x, msg.twist.angular.z) == (-0.2, 1.5)
    assert msg.header.stamp == obs.header.stamp
    assert world_side.check_command(msg, 4, LIMITS).usable


def test_events_message_carries_every_record() -> None:
    events = Events(
        picked_up=np.array([True, False]),
        delivered=np.array([False, True]),
        delivered_base=np.array([-1, 1]),
        records=[Event("pickup", 9, 0, 0.3, 0.4, -1), Event("delivery", 9, 1, 0.9, 0.9, 1)],
    )
    msg = _through_cdr(world_side.events_message(events, 9, 1.0, 12))
    assert isinstance(msg, WorldEvents) and (msg.tick, msg.delivered_total) == (9, 12)
    assert stamps.seconds(msg.header.stamp) == pytest.approx(1.0)
    kinds = [(e.type, e.robot_id, e.base) for e in msg.events]
    assert kinds == [(1, 0, -1), (2, 1, 1)]
    assert (msg.events[1].position.x, msg.events[1].position.y) == (0.9, 0.9)


def test_decision_record_to_message() -> None:
    row = DecisionRow(
        tick=40, time=4.0, row=0, robot_id=3, stage=2, method="modular",
        action_space="vectorial", sensor_state=(0, 1, 0, 0, 0, 0, 0, 1), full_state=130,
        votes=(0, 5, 2, 3, 4, 5, 6, 3), distribution=(0.5, 0, 0, 0.25, 0, 0.25, 0, 0),
        action=5, robots_in_collision=3, learning=True, previous_valid=True,
        previous_collision_time=1.2, previous_productive_time=3.4, previous_reward=-1.5,
    )  # fmt: skip
    msg = _through_cdr(robot_side.decision_message(row))
    assert isinstance(msg, DecisionRecord)
    assert (msg.tick, msg.robot_id, msg.stage, msg.action, msg.full_state) == (40, 3, 2, 5, 130)
    assert msg.action_space == DecisionRecord.ACTIONS_VECTORIAL
    assert list(msg.votes) == list(row.votes) and list(msg.sensor_state) == list(row.sensor_state)
    assert list(msg.distribution) == pytest.approx(row.distribution)
    assert (msg.previous_collision_time, msg.previous_reward) == (1.2, -1.5)


def test_stamp_round_trip() -> None:
    for seconds in (0.0, 0.1, 12.3, 43200.0):
        assert stamps.seconds(stamps.stamp(seconds)) == pytest.approx(seconds, abs=1e-9)


def test_observation_message_type() -> None:
    msg = world_side.observation_message(_observation(1), 0, 0, GEOMETRY)
    assert isinstance(msg, RobotObservation)
    assert msg.scan.angle_increment == pytest.approx(math.pi / 4)


def test_a_tick_of_messages_converts_to_the_batch_of_their_rows() -> None:
    world = _observation(4)
    msgs = [_through_cdr(world_side.observation_message(world, r, r, GEOMETRY)) for r in range(4)]
    batch = robot_side.observations_from_messages(msgs, DT)
    assert batch.tick == world.tick and batch.time == world.time
    for name in ("ranges", "kinds", "neighbour_heading", "neighbour_state", "pose", "carrying"):
        got, want = getattr(batch, name), getattr(world, name)
        assert got.shape == want.shape and got.dtype == want.dtype, name
        np.testing.assert_array_equal(got, want, err_msg=name)


def test_the_patched_observation_bytes_are_the_messages_rclpy_builds() -> None:
    # What the arena publishes (observation_cdr) against observation_message's objects
    # serialized by rclpy: decoded alike and of one length (CDR padding is undefined);
    # robots 10 and 11 have longer frame ids, hence other offsets
    from sim_world.ros.observation_cdr import ObservationBytes

    robots = 12
    patched = ObservationBytes(robots, GEOMETRY)
    for tick in (0, 1, 37, 10**9):
        observation = _observation(robots, tick)
        datas = patched.fill(observation)
        assert patched.last == datas
        for i, data in enumerate(datas):
            expected = serialize_message(
                world_side.observation_message(observation, i, i, GEOMETRY)
            )
            assert len(data) == len(expected)
            got = deserialize_message(data, RobotObservation)
            want = deserialize_message(expected, RobotObservation)
            # NaN headings (no robot in the sector) compare unequal: compare their bits
            assert bytes(got.neighbour_heading) == bytes(want.neighbour_heading)
            got.neighbour_heading = want.neighbour_heading = np.zeros(8, np.float32)
            assert got == want, (tick, i)
            assert got.tick == tick and got.robot_id == i
