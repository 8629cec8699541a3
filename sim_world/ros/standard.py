"""The standard interfaces of the arena: what a stock ROS 2 tool expects of a robot.

Beside the lockstep topics (swarm_msgs), the arena publishes for robot i

- ``/robot_<i>/scan`` (sensor_msgs/LaserScan, frame ``robot_<i>/base_link``):
  the 8 sectors, ranges measured from the robot's centre (the frame's
  origin), so a LaserScan display draws each reading where the object is
  (for the ``argos`` sensor model exactly, along the sensor's axis; for the
  ``sector`` model somewhere within +-22.5 deg of it);
- ``/robot_<i>/odom`` (nav_msgs/Odometry): the ground-truth pose and the
  tick's mean velocity in the body frame, ``robot_<i>/odom`` ->
  ``robot_<i>/base_link``;
- ``/tf``: the same transforms for every robot in one message, and
  ``/tf_static`` (once, latched): ``arena`` -> ``robot_<i>/odom``, the
  identity (ground-truth odometry never drifts, so each robot's odom frame
  is the arena's; it exists so that per-robot tools find the frame they
  expect);
- ``/diagnostics`` (diagnostic_msgs/DiagnosticArray): the counters of
  ``/world/status`` as key-value pairs, one status for the run and one per
  robot.

Every message is stamped with the simulated time of the tick it shows. A
topic nobody subscribes to costs nothing: its message is not even built.
The per-tick messages go out as serialized bytes patched in place
(`sim_world.ros.cdr`), built once from the reference messages below
(`scan_message`, `odometry_message`, `tf_message`). No rclpy node here:
`StandardTopics` gets the node to create its publishers.
"""

from __future__ import annotations

import math
import struct
from time import monotonic
from typing import Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

from sim_world.ros import cdr
from sim_world.ros.conversions import SECTOR
from swarm_contracts.ros import topics
from swarm_contracts.ros.stamps import stamp

RECOUNT = 0.25
"""Wall seconds between two counts of the standard topics' readers (`StandardTopics`)."""


def scan_limits(config: Any) -> tuple[float, float]:
    """(range_min, range_max) of the standard scan, m from the robot's centre.

    The world reports distances from the body surface (divided by the body
    scale); nothing is nearer than the surface. range_min is the body radius
    plus the sensor's near limit only when the world clamps readings to it
    (``sensor.clamp_below_min``), else the radius alone, so that no reading
    is below range_min (a viewer would drop it).
    """
    sensor, scale, radius = config.sensor, config.body_scale, config.body_radius
    near = sensor.range_min * scale if sensor.clamp_below_min else 0.0
    return radius + near, radius + sensor.range_max * scale


def scan_ranges(ranges: np.ndarray, config: Any) -> np.ndarray:
    """World readings ``(..., 8)`` (m from the surface, inf = nothing) as centre ranges, m."""
    low, _ = scan_limits(config)
    centre = np.asarray(ranges, dtype=float) * config.body_scale + config.body_radius
    return np.maximum(centre, low)  # overlapping bodies (push) read below the surface


def quaternion_z(theta: float) -> tuple[float, float]:
    """(z, w) of the unit quaternion turning by `theta` rad about z (x = y = 0)."""
    return math.sin(theta / 2), math.cos(theta / 2)


def body_velocity(before: np.ndarray, after: np.ndarray, dt: float) -> np.ndarray:
    """``(N, 3)`` mean velocity over a tick in the body frame at `before`: vx, vy m/s, w rad/s.

    `before` and `after` are poses ``(N, 3)`` (x, y, theta) one tick of `dt` s apart.
    """
    delta = np.asarray(after, dtype=float) - np.asarray(before, dtype=float)
    theta = np.asarray(before, dtype=float)[:, 2]
    cos, sin = np.cos(theta), np.sin(theta)
    out = np.empty_like(delta)
    out[:, 0] = (cos * delta[:, 0] + sin * delta[:, 1]) / dt
    out[:, 1] = (-sin * delta[:, 0] + cos * delta[:, 1]) / dt
    out[:, 2] = (delta[:, 2] + math.pi) % (2 * math.pi) - math.pi
    out[:, 2] /= dt
    return out


def _transform(parent: str, child: str) -> TransformStamped:
    out = TransformStamped()
    out.header.frame_id, out.child_frame_id = parent, child
    out.transform.rotation.w = 1.0
    return out


def static_transforms(robots: int) -> TFMessage:
    """``arena`` -> ``robot_<i>/odom`` for every robot: the identity, stamped 0."""
    return TFMessage(
        transforms=[_transform(topics.ARENA_FRAME, topics.odom_frame(i)) for i in range(robots)]
    )


def diagnostics(status: dict[str, Any], time: float) -> DiagnosticArray:
    """The arena's status counters (`ArenaNode.status`) as a DiagnosticArray at `time` s.

    One ``arena: run`` status (OK; WARN while a robot is absent or a fault was
    counted) with every scalar counter and each fault's total, then one
    ``arena: robot_<i>`` status per robot with its fault counts (WARN when
    absent).
    """
    msg = DiagnosticArray()
    msg.header.stamp = stamp(time)
    faults, absent = status.get("faults", {}), set(status.get("absent", []))
    run = DiagnosticStatus(name="arena: run", hardware_id="arena")
    run.level = DiagnosticStatus.WARN if absent or faults else DiagnosticStatus.OK
    run.message = f"{len(absent)} absent, {sum(faults.values())} faults" if run.level else "ok"
    scalars = {k: v for k, v in status.items() if not isinstance(v, dict | list)}
    scalars["absent"] = len(absent)
    run.values = [KeyValue(key=k, value=_text(v)) for k, v in sorted(scalars.items())]
    run.values += [KeyValue(key=f"faults.{k}", value=str(n)) for k, n in sorted(faults.items())]
    msg.status.append(run)
    per_robot = status.get("faults_per_robot", {})
    for robot in range(int(status.get("robots", 0))):
        counts = per_robot.get(str(robot), {})
        item = DiagnosticStatus(name=f"arena: {topics.namespace(robot)[1:]}", hardware_id="arena")
        item.level = DiagnosticStatus.WARN if robot in absent else DiagnosticStatus.OK
        item.message = "absent" if robot in absent else "present"
        item.values = [KeyValue(key="absent", value=str(int(robot in absent)))]
        item.values += [KeyValue(key=k, value=str(n)) for k, n in sorted(counts.items())]
        msg.status.append(item)
    return msg


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return str(int(value))  # a number Foxglove can plot
    if isinstance(value, float):
        return repr(value)
    return str(value)


def scan_message(robot: int, config: Any, ranges: Any, time: Any) -> LaserScan:
    """Robot `robot`'s LaserScan: `ranges` (8, m from the centre), stamped `time` (a ROS Time)."""
    low, high = scan_limits(config)
    scan = LaserScan()
    scan.header.frame_id, scan.header.stamp = topics.frame_id(robot), time
    scan.angle_min, scan.angle_increment, scan.angle_max = 0.0, SECTOR, 7 * SECTOR
    scan.scan_time, scan.range_min, scan.range_max = float(config.dt), low, high
    scan.ranges = [float(r) for r in ranges]
    return scan


def odometry_message(robot: int, pose: tuple, twist: tuple, time: Any) -> Odometry:
    """Robot `robot`'s Odometry: `pose` (x, y, qz, qw), `twist` (vx, vy, wz), stamped `time`."""
    odom = Odometry()
    odom.header.frame_id, odom.child_frame_id = topics.odom_frame(robot), topics.frame_id(robot)
    odom.header.stamp = time
    p = odom.pose.pose
    p.position.x, p.position.y, p.orientation.z, p.orientation.w = pose
    t = odom.twist.twist
    t.linear.x, t.linear.y, t.angular.z = twist
    return odom


def tf_message(poses: list[tuple], times: list[Any]) -> TFMessage:
    """``robot_<i>/odom`` -> ``robot_<i>/base_link`` for every robot: `poses[i]` (x, y, qz, qw)."""
    out = TFMessage()
    for i, ((x, y, qz, qw), time) in enumerate(zip(poses, times, strict=True)):
        transform = _transform(topics.odom_frame(i), topics.frame_id(i))
        transform.header.stamp = time
        t = transform.transform
        t.translation.x, t.translation.y, t.rotation.z, t.rotation.w = x, y, qz, qw
        out.transforms.append(transform)
    return out


def _time(sec: int, nanosec: int) -> Any:
    from builtin_interfaces.msg import Time

    return Time(sec=sec, nanosec=nanosec)


class Templates:
    """The serialized standard messages of `robots` robots, patched in place each tick."""

    def __init__(self, config: Any, robots: int) -> None:
        values, stamps = cdr.sentinels(), cdr.stamp_sentinels()

        def take(n: int) -> list[float]:
            return [next(values) for _ in range(n)]

        self.scans, self.odoms = [], []
        for i in range(robots):
            ranges, (sec, ns) = take(8), next(stamps)
            scan = scan_message(i, config, ranges, _time(sec, ns))
            marks = {"stamp": cdr.STAMP.pack(sec, ns), "ranges": struct.pack("<8f", *ranges)}
            self.scans.append(cdr.Template(scan, marks))
            pose, twist, (sec, ns) = take(4), take(3), next(stamps)
            odom = odometry_message(i, pose, twist, _time(sec, ns))
            marks = {"stamp": cdr.STAMP.pack(sec, ns), "xy": cdr.PAIR.pack(*pose[:2]),
                     "zw": cdr.PAIR.pack(*pose[2:]), "vxy": cdr.PAIR.pack(*twist[:2]),
                     "wz": cdr.ONE.pack(twist[2])}  # fmt: skip
            self.odoms.append(cdr.Template(odom, marks))
        poses = [take(4) for _ in range(robots)]
        times = [next(stamps) for _ in range(robots)]
        marks = {}
        for i, (pose, (sec, ns)) in enumerate(zip(poses, times, strict=True)):
            marks |= {f"stamp{i}": cdr.STAMP.pack(sec, ns), f"xy{i}": cdr.PAIR.pack(*pose[:2]),
                      f"zw{i}": cdr.PAIR.pack(*pose[2:])}  # fmt: skip
        self.tf = cdr.Template(tf_message(poses, [_time(*t) for t in times]), marks)

    def scan(self, robot: int, ranges: np.ndarray, sec: int, ns: int) -> bytes:
        """Robot `robot`'s LaserScan bytes: `ranges` (8,) m from the centre, at (sec, ns)."""
        template = self.scans[robot]
        template.set(cdr.STAMP, "stamp", sec, ns)
        template.put("ranges", np.ascontiguousarray(ranges, dtype="<f4").tobytes())
        return template.data()

    def odom(self, robot: int, pose: tuple, twist: tuple, sec: int, ns: int) -> bytes:
        """Robot `robot`'s Odometry bytes: `pose` (x, y, qz, qw), `twist` (vx, vy, wz)."""
        template = self.odoms[robot]
        template.set(cdr.STAMP, "stamp", sec, ns)
        template.set(cdr.PAIR, "xy", pose[0], pose[1])
        template.set(cdr.PAIR, "zw", pose[2], pose[3])
        template.set(cdr.PAIR, "vxy", twist[0], twist[1])
        template.set(cdr.ONE, "wz", twist[2])
        return template.data()

    def transforms(self, poses: list[tuple], sec: int, ns: int) -> bytes:
        """The /tf bytes: every robot's `poses[i]` (x, y, qz, qw) at (sec, ns)."""
        template = self.tf
        for i, (x, y, qz, qw) in enumerate(poses):
            template.set(cdr.STAMP, f"stamp{i}", sec, ns)
            template.set(cdr.PAIR, f"xy{i}", x, y)
            template.set(cdr.PAIR, f"zw{i}", qz, qw)
        return template.data()


class StandardTopics:
    """The standard publishers of arena node `node` for `robots` robots of world `config`.

    The messages go out as CDR bytes patched in place (`Templates`);
    `publish` sends those of one observation, `publish_diagnostics` the counters.
    """

    def __init__(self, node: Any, config: Any, robots: int) -> None:
        self.config, self.robots, self.dt = config, robots, config.dt
        self.scan_pubs = [
            node.create_publisher(LaserScan, topics.robot_topic(i, topics.SCAN), topics.STANDARD)
            for i in range(robots)
        ]
        self.odom_pubs = [
            node.create_publisher(Odometry, topics.robot_topic(i, topics.ODOM), topics.STANDARD)
            for i in range(robots)
        ]
        self.tf_pub = node.create_publisher(TFMessage, topics.TF, topics.STANDARD)
        self.static_pub = node.create_publisher(TFMessage, topics.TF_STATIC, topics.LATCHED)
        self.diagnostics_pub = node.create_publisher(
            DiagnosticArray, topics.DIAGNOSTICS, topics.STANDARD
        )
        self.static_pub.publish(static_transforms(robots))
        self.templates = Templates(config, robots)
        self.previous: np.ndarray | None = None  # the pose of the previous tick
        self._checked = -np.inf  # wall time the readers were last counted (`_listeners`)
        self._scanned: list[int] = []
        self._wanted: list[int] = []
        self._tf = False

    def names(self) -> list[str]:
        """Every topic published here."""
        robots = range(self.robots)
        return [
            *(topics.robot_topic(i, topics.SCAN) for i in robots),
            *(topics.robot_topic(i, topics.ODOM) for i in robots),
            topics.TF,
            topics.TF_STATIC,
            topics.DIAGNOSTICS,
        ]

    def publish(self, observation: Any) -> None:
        """Publish scans, odometry and /tf of `observation` (the world's, all rows)."""
        now = stamp(float(observation.time))
        sec, ns = now.sec, now.nanosec
        pose = np.asarray(observation.pose, dtype=float)
        first = self.previous is None or int(observation.tick) == 0
        velocity = np.zeros_like(pose) if first else body_velocity(self.previous, pose, self.dt)
        self.previous = pose.copy()
        scanned, wanted, tf = self._listeners()
        if scanned:
            ranges = scan_ranges(observation.ranges[scanned], self.config)
            for row, i in enumerate(scanned):
                self.scan_pubs[i].publish(self.templates.scan(i, ranges[row], sec, ns))
        if not (wanted or tf):
            return
        poses = [(x, y, *quaternion_z(theta)) for x, y, theta in pose.tolist()]
        for i in wanted:
            twist = tuple(velocity[i].tolist())
            self.odom_pubs[i].publish(self.templates.odom(i, poses[i], twist, sec, ns))
        if tf:
            self.tf_pub.publish(self.templates.transforms(poses, sec, ns))

    def _listeners(self) -> tuple[list[int], list[int], bool]:
        """(robots whose scan has readers, whose odometry has, /tf has), counted anew
        every `RECOUNT` wall s: 73 counts per tick at 36 robots cost the arena ~5 %
        of its time; a new reader gets its first message within RECOUNT s."""
        now = monotonic()
        if now - self._checked >= RECOUNT:
            self._checked = now
            self._scanned = [i for i, p in enumerate(self.scan_pubs) if p.get_subscription_count()]
            self._wanted = [i for i, p in enumerate(self.odom_pubs) if p.get_subscription_count()]
            self._tf = self.tf_pub.get_subscription_count() > 0
        return self._scanned, self._wanted, self._tf

    def publish_diagnostics(self, status: dict[str, Any], time: float) -> None:
        """Publish `status` (the arena's counters) on /diagnostics, if anyone listens."""
        if self.diagnostics_pub.get_subscription_count():
            self.diagnostics_pub.publish(diagnostics(status, time))
