"""Topic names and QoS profiles of a swarm run, named in one place.

Every node of the run (arena, controllers, recorder, benchmarks) takes its
topic names and QoS from here, so that a change cannot leave two ends
mismatched.

Topics (robot ``i`` runs in namespace ``/robot_<i>``):

- ``/robot_<i>/observation``  swarm_msgs/RobotObservation  arena -> robot, one per tick
- ``/robot_<i>/command``      swarm_msgs/RobotCommand      robot -> arena, one per tick
- ``/robot_<i>/decision``     swarm_msgs/DecisionRecord    robot, one per collision stage
- ``/clock``                  rosgraph_msgs/Clock          arena, one per tick
- ``/world/events``           swarm_msgs/WorldEvents       arena, one per tick (also empty)
- ``/world/markers``          visualization_msgs/MarkerArray arena, a few per simulated second
- ``/world/status``           std_msgs/String (JSON)       arena, counters, about once per second
- ``/robot_<i>/scan``         sensor_msgs/LaserScan        arena, one per tick (standard)
- ``/robot_<i>/odom``         nav_msgs/Odometry            arena, one per tick (ground truth)
- ``/robot_<i>/cmd_vel``      geometry_msgs/Twist          anyone -> arena (real-time mode)
- ``/tf``                     tf2_msgs/TFMessage           arena, robot_<i>/odom -> base_link
- ``/tf_static``              tf2_msgs/TFMessage           arena, arena -> robot_<i>/odom, once
- ``/diagnostics``            diagnostic_msgs/DiagnosticArray arena, the status counters
- ``/swarm/announce``         swarm_msgs/Announce          controllers, one per robot (handshake)
- ``/swarm/recorder``         swarm_msgs/Announce          recorders (handshake, liveliness)
- ``/swarm/run``              swarm_msgs/Announce          arena, its run id (handshake)
"""

from __future__ import annotations

from rclpy.duration import Duration
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)

from swarm_contracts.ros.names import (
    ANNOUNCE,
    ARENA_FRAME,
    CLOCK,
    CMD_VEL,
    COMMAND,
    DECISION,
    DIAGNOSTICS,
    EVENTS,
    MARKERS,
    NAMESPACE_PREFIX,
    OBSERVATION,
    ODOM,
    RECORDER_ANNOUNCE,
    ROBOT_TOPICS,
    RUN,
    SCAN,
    STANDARD_ROBOT_TOPICS,
    STATUS,
    TF,
    TF_STATIC,
    frame_id,
    namespace,
    odom_frame,
    robot_from_namespace,
    robot_topic,
)

__all__ = [
    "ANNOUNCE",
    "ANNOUNCE_READER",
    "ANNOUNCE_WRITER",
    "ARENA_FRAME",
    "CLOCK",
    "CLOCK_QOS",
    "CMD_VEL",
    "COMMAND",
    "COMMAND_INPUT",
    "DECISION",
    "DIAGNOSTICS",
    "EVENTS",
    "LATCHED",
    "LOCKSTEP",
    "MARKERS",
    "NAMESPACE_PREFIX",
    "OBSERVATION",
    "ODOM",
    "RECORDER",
    "RECORDER_ANNOUNCE",
    "RECORDER_LEASE",
    "RECORDER_READER",
    "RECORDER_WRITER",
    "RECORDS",
    "ROBOT_TOPICS",
    "RUN",
    "SCAN",
    "STANDARD",
    "STANDARD_ROBOT_TOPICS",
    "STATUS",
    "TF",
    "TF_STATIC",
    "frame_id",
    "namespace",
    "odom_frame",
    "robot_from_namespace",
    "robot_topic",
]

# Lockstep traffic: reliable, so that no tick's observation or command is
# lost, and a history deep enough that a recorder lagging a few hundred ticks
# behind the run still receives every message (a reliable keep-last writer
# drops the oldest sample when its history is full, acknowledged or not).
# Each topic has one writer per robot, so the depth need not grow with N.
LOCKSTEP = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=500,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)

# Decision records: one per collision stage, much rarer than ticks.
RECORDS = LOCKSTEP

# /clock: reliable writer (compatible with rclpy's best-effort TimeSource
# reader and with a reliable recorder); a sim-time subscriber needs only the
# newest sample, the recorder gets the deep history.
CLOCK_QOS = LOCKSTEP

# Arena status and markers: the newest sample matters; transient local so a
# late RViz/Foxglove or `status` listener gets the last one at once.
LATCHED = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)

# The standard topics (scan, odom, /tf, /diagnostics): as LOCKSTEP, so that
# a lagging recorder loses none; a best-effort viewer (RViz's sensor QoS)
# matches a reliable writer too. /tf_static is LATCHED, as tf2 has it.
STANDARD = LOCKSTEP

# robot_<i>/cmd_vel, read by the arena: reliable writers (teleop_twist_keyboard)
# and best-effort ones alike match a best-effort reader; only the newest counts.
COMMAND_INPUT = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=DurabilityPolicy.VOLATILE,
)

# The recorder's readers: reliable, deep, volatile (a transient-local
# writer still delivers its last sample to a volatile reader).
RECORDER = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=2000,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)

# The handshake (/swarm/announce, /swarm/recorder, /swarm/run): reliable and
# transient local, so that an arena started after its controllers (or
# restarted) gets every writer's newest announcement at once. A writer keeps
# only its newest one (LATCHED); a reader keeps many, because one keyless
# topic's history is shared by all its writers (36 controllers announce at once).
ANNOUNCE_WRITER = LATCHED
ANNOUNCE_READER = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1000,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)

RECORDER_LEASE = 5.0
"""Wall seconds without a sign of life after which the arena takes a recorder for dead.

DDS asserts the liveliness of a writer with AUTOMATIC liveliness by itself
while its process lives; a killed process stops asserting it. Not shorter:
a loaded 2-core machine must not make a live recorder look dead."""


def _with_lease(profile: QoSProfile) -> QoSProfile:
    return QoSProfile(
        history=profile.history,
        depth=profile.depth,
        reliability=profile.reliability,
        durability=profile.durability,
        liveliness=LivelinessPolicy.AUTOMATIC,
        liveliness_lease_duration=Duration(seconds=RECORDER_LEASE),
    )


# /swarm/recorder: as the announcements, with a liveliness lease (writer and
# reader alike: a reader's lease may not be shorter than its writers').
RECORDER_WRITER = _with_lease(ANNOUNCE_WRITER)
RECORDER_READER = _with_lease(ANNOUNCE_READER)
