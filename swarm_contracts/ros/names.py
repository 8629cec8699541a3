"""Topic names of a swarm run (no rclpy here, so bag readers can use them without ROS).

`swarm_contracts.ros.topics` re-exports these next to the QoS profiles; the list of
topics and their types is in its docstring and in docs/ros.md.
"""

from __future__ import annotations

import re

NAMESPACE_PREFIX = "robot_"
OBSERVATION = "observation"
COMMAND = "command"
DECISION = "decision"
CLOCK = "/clock"
EVENTS = "/world/events"
MARKERS = "/world/markers"
STATUS = "/world/status"
ROBOT_TOPICS = (OBSERVATION, COMMAND, DECISION)

# The standard interfaces beside the lockstep ones (docs/ros.md, "Standard
# topics and frames"): per robot a LaserScan, ground-truth odometry and a
# Twist input (real-time mode), and the run's transforms and diagnostics.
SCAN = "scan"
ODOM = "odom"
CMD_VEL = "cmd_vel"
STANDARD_ROBOT_TOPICS = (SCAN, ODOM, CMD_VEL)
TF = "/tf"
TF_STATIC = "/tf_static"
DIAGNOSTICS = "/diagnostics"
ARENA_FRAME = "arena"
"""The fixed frame: origin at the arena's lower-left corner, x right, y up, z up."""

_NAMESPACE = re.compile(rf"^/?{NAMESPACE_PREFIX}(\d+)/?$")


def namespace(robot: int) -> str:
    """The namespace of robot `robot`, e.g. ``/robot_3``."""
    return f"/{NAMESPACE_PREFIX}{robot}"


def robot_topic(robot: int, name: str) -> str:
    """The fully qualified topic `name` (of ROBOT_TOPICS or STANDARD_ROBOT_TOPICS) of `robot`."""
    if name not in ROBOT_TOPICS + STANDARD_ROBOT_TOPICS:
        known = ROBOT_TOPICS + STANDARD_ROBOT_TOPICS
        raise ValueError(f"unknown robot topic {name!r}; expected one of {known}")
    return f"{namespace(robot)}/{name}"


def robot_from_namespace(ns: str) -> int | None:
    """The robot index encoded in a namespace like ``/robot_3``; None if it is not one."""
    match = _NAMESPACE.match(ns)
    return int(match.group(1)) if match else None


def frame_id(robot: int) -> str:
    """The body frame of robot `robot`, e.g. ``robot_3/base_link``."""
    return f"{NAMESPACE_PREFIX}{robot}/base_link"


def odom_frame(robot: int) -> str:
    """The odometry frame of robot `robot`, e.g. ``robot_3/odom`` (it coincides with arena)."""
    return f"{NAMESPACE_PREFIX}{robot}/odom"


# The start-up handshake (swarm_msgs/Announce on each; docs/ros.md, "Start-up").
ANNOUNCE = "/swarm/announce"  # controllers -> arena, recorder: one per robot
RECORDER_ANNOUNCE = "/swarm/recorder"  # recorders -> arena (with a liveliness lease)
RUN = "/swarm/run"  # arena -> all: the run id
