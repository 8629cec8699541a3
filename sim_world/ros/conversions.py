"""World-side conversions: observation rows to messages, command messages to rows.

The arena node calls these; they hold no state and touch no rclpy node. The
robot side (message to observation, command to message) lives in
`swarm_rl.ros.conversions`; the two are tested as a round trip.

Observations go out lossless where the message allows it: the pose is
float64; sensor ranges and neighbour headings are float32 in the message
(`sensor_msgs/LaserScan` fixes that), so the world core must hand out values
already representable in float32 for a ROS run to match an in-process one.
"""

from __future__ import annotations

import array
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from geometry_msgs.msg import Point
from swarm_msgs.msg import RobotCommand, RobotObservation, WorldEvent, WorldEvents

from swarm_contracts.ros import topics
from swarm_contracts.ros.stamps import stamp

SECTOR = math.pi / 4  # the 8 sensors are 45 degrees apart
LED_MAX = RobotObservation.LED_AVOIDING

# Reasons a command is dropped (the world uses a zero command instead) or
# clamped; the arena counts each, per robot.
DROP_NOT_FINITE = "not_finite"
DROP_WRONG_ROBOT = "wrong_robot"
DROP_BAD_LED = "bad_led"
DROP_WRONG_TICK = "wrong_tick"
CLAMP_LINEAR = "clamped_linear"
CLAMP_ANGULAR = "clamped_angular"


def _floats(values: np.ndarray) -> array.array:
    out = array.array("f")
    out.frombytes(np.ascontiguousarray(values, dtype=np.float32).tobytes())
    return out


@dataclass(frozen=True)
class ScanGeometry:
    """The fixed fields of every robot's LaserScan: sensor range limits, metres."""

    range_min: float
    range_max: float


def empty_observation(robot: int, geometry: ScanGeometry) -> RobotObservation:
    """A RobotObservation for robot `robot` with its constant fields set (frame, scan limits)."""
    msg = RobotObservation()
    msg.header.frame_id = msg.scan.header.frame_id = topics.frame_id(robot)
    msg.robot_id = robot
    scan = msg.scan
    scan.angle_min = 0.0
    scan.angle_increment = SECTOR
    scan.angle_max = 7 * SECTOR
    scan.range_min = geometry.range_min
    scan.range_max = geometry.range_max
    return msg


def observation_message(
    observation: Any, row: int, robot: int, geometry: ScanGeometry,
    out: RobotObservation | None = None,
) -> RobotObservation:  # fmt: skip
    """Row `row` of a world `Observation` as robot `robot`'s RobotObservation message.

    `observation` has the arrays of the architecture contract: ``ranges (B, 8)``
    m, ``kinds (B, 8)``, ``neighbour_heading (B, 8)`` rad, ``neighbour_state
    (B, 8)``, ``pose (B, 3)`` (x m, y m, theta rad), ``carrying (B,)``, and the
    scalars ``tick`` and ``time`` (s). `out` (from `empty_observation`, for the
    same robot) is filled in place instead of building a new message.
    """
    msg = out if out is not None else empty_observation(robot, geometry)
    msg.header.stamp = msg.scan.header.stamp = stamp(float(observation.time))
    msg.tick = int(observation.tick)
    msg.scan.ranges = _floats(observation.ranges[row])
    msg.kind = np.asarray(observation.kinds[row], dtype=np.uint8)
    msg.neighbour_heading = np.asarray(observation.neighbour_heading[row], dtype=np.float32)
    msg.neighbour_state = np.asarray(observation.neighbour_state[row], dtype=np.uint8)
    x, y, theta = observation.pose[row].tolist()
    msg.pose.x, msg.pose.y, msg.pose.theta = x, y, theta
    msg.carrying = bool(observation.carrying[row])
    return msg


@dataclass(frozen=True)
class CommandLimits:
    """What a command may ask of a robot: |linear| m/s and |angular| rad/s."""

    max_linear: float
    max_angular: float


@dataclass(frozen=True)
class CheckedCommand:
    """A command message after validation.

    `usable` is False when the command must be dropped (then `linear`,
    `angular` and `led` are zero); `problems` names every drop or clamp
    reason found (one of the ``DROP_*`` / ``CLAMP_*`` constants).
    """

    linear: float
    angular: float
    led: int
    usable: bool
    problems: tuple[str, ...]


ZERO = CheckedCommand(0.0, 0.0, 0, False, ())


def check_command(msg: RobotCommand, robot: int, limits: CommandLimits) -> CheckedCommand:
    """Validate robot `robot`'s command: drop NaN/inf, a foreign id or a bad LED; clamp speeds.

    The tick is checked by the lockstep collector, which knows the current tick.
    """
    linear, angular = msg.twist.linear.x, msg.twist.angular.z
    if msg.robot_id != robot:
        return CheckedCommand(0.0, 0.0, 0, False, (DROP_WRONG_ROBOT,))
    if not (math.isfinite(linear) and math.isfinite(angular)):
        return CheckedCommand(0.0, 0.0, 0, False, (DROP_NOT_FINITE,))
    if msg.led_state > LED_MAX:
        return CheckedCommand(0.0, 0.0, 0, False, (DROP_BAD_LED,))
    problems = []
    if abs(linear) > limits.max_linear:
        linear = math.copysign(limits.max_linear, linear)
        problems.append(CLAMP_LINEAR)
    if abs(angular) > limits.max_angular:
        angular = math.copysign(limits.max_angular, angular)
        problems.append(CLAMP_ANGULAR)
    return CheckedCommand(linear, angular, int(msg.led_state), True, tuple(problems))


def events_message(
    events: Any, tick: int, end_time: float, delivered_total: int, robot_of_row: Any = None
) -> WorldEvents:
    """One tick's world `Events` as a WorldEvents message.

    `events.records` is a list of ``Event(kind, tick, robot, x, y, base)``
    (kind "pickup" or "delivery"); `end_time` is the simulated time at the end
    of the tick, s; `delivered_total` counts deliveries since the start of the
    run. `robot_of_row` maps a record's robot (a row index) to the robot id.
    """
    msg = WorldEvents()
    msg.header.stamp = stamp(end_time)
    msg.header.frame_id = "arena"
    msg.tick = tick
    msg.delivered_total = delivered_total
    for record in events.records:
        item = WorldEvent()
        item.type = (
            WorldEvent.PUCK_DELIVERED if record.kind == "delivery" else WorldEvent.PUCK_PICKED_UP
        )
        item.tick = int(record.tick)
        item.stamp = msg.header.stamp
        row = int(record.robot)
        item.robot_id = row if robot_of_row is None else int(robot_of_row[row])
        item.position = Point(x=float(record.x), y=float(record.y), z=0.0)
        item.base = int(record.base) if record.kind == "delivery" else -1
        msg.events.append(item)
    return msg
