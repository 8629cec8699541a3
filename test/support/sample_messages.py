"""One non-trivial message of each custom type, built the same way in every process.

The DDS round-trip test publishes these from one process and compares what
another receives against its own copy, field by field (ROS messages compare
by value).
"""

from __future__ import annotations

import math

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose2D, Twist, Vector3
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header
from swarm_msgs.msg import (
    DecisionRecord,
    RobotCommand,
    RobotObservation,
    WorldEvent,
    WorldEvents,
)


def _header(tick: int, robot: int) -> Header:
    return Header(
        stamp=Time(sec=tick // 10, nanosec=(tick % 10) * 100_000_000),
        frame_id=f"robot_{robot}/base_link",
    )


def observation() -> RobotObservation:
    """A robot seeing a wall ahead and a carrying robot at 90 degrees."""
    scan = LaserScan(
        header=_header(1234, 3),
        angle_min=0.0,
        angle_max=7 * math.pi / 4,
        angle_increment=math.pi / 4,
        range_min=0.0,
        range_max=0.255,
        ranges=[0.031, math.inf, 0.012, math.inf, math.inf, 0.2, math.inf, math.inf],
    )
    return RobotObservation(
        header=_header(1234, 3),
        tick=1234,
        robot_id=3,
        scan=scan,
        kind=[2, 0, 1, 0, 0, 2, 0, 0],
        neighbour_heading=[math.nan, math.nan, -1.5, math.nan] + [math.nan] * 4,
        neighbour_state=[0, 0, RobotObservation.LED_CARRYING, 0, 0, 0, 0, 0],
        pose=Pose2D(x=0.61, y=0.25, theta=-2.5),
        carrying=True,
    )


def command() -> RobotCommand:
    """A command turning left at cruising speed."""
    return RobotCommand(
        header=_header(1234, 3),
        tick=1234,
        robot_id=3,
        twist=Twist(linear=Vector3(x=0.15), angular=Vector3(z=1.25)),
        led_state=RobotObservation.LED_AVOIDING,
    )


def decision() -> DecisionRecord:
    """A modular decision whose previous stage earned a negative reward."""
    return DecisionRecord(
        header=_header(1234, 3),
        tick=1234,
        robot_id=3,
        stage=17,
        method="modular",
        action_space=DecisionRecord.ACTIONS_VECTORIAL,
        sensor_state=[0, 0, 1, 0, 0, 0, 0, 1],
        full_state=0b10000100,
        votes=[0, 1, 5, 3, 4, 5, 6, 3],
        distribution=[0.1, 0.05, 0.0, 0.35, 0.1, 0.2, 0.15, 0.05],
        action=3,
        robots_in_collision=3,
        learning=True,
        previous_valid=True,
        previous_collision_time=2.5,
        previous_productive_time=41.0,
        previous_reward=-11.5,
    )


def event() -> WorldEvent:
    """Robot 3 dropping a puck in base 1."""
    return WorldEvent(
        type=WorldEvent.PUCK_DELIVERED,
        tick=1234,
        stamp=Time(sec=123, nanosec=500_000_000),
        robot_id=3,
        position=Point(x=1.05, y=1.1, z=0.0),
        base=1,
    )


def events() -> WorldEvents:
    """A tick with a pickup and a delivery."""
    pickup = WorldEvent(
        type=WorldEvent.PUCK_PICKED_UP,
        tick=1234,
        stamp=Time(sec=123, nanosec=500_000_000),
        robot_id=0,
        position=Point(x=0.2, y=0.3),
        base=-1,
    )
    return WorldEvents(
        header=_header(1234, 0), tick=1234, delivered_total=42, events=[pickup, event()]
    )


ALL = {
    "observation": observation,
    "command": command,
    "decision": decision,
    "event": event,
    "events": events,
}
"""Topic name -> factory of the message published on it."""
