"""Every robot's RobotObservation of a tick as patched CDR bytes (`sim_world.ros.cdr`).

The arena publishes N observations a tick. Built as message objects, each
costs a fill in Python and then rclpy's conversion of the object to C at
publish; here each robot's message is serialized once (with sentinels in
the fields that change), and a tick only overwrites those bytes: the
stamps, the tick, the 8 ranges and neighbour headings (float32, as the
message holds them), the 8 kinds and neighbour states, the pose and
`carrying`. The frame ids, robot id and scan limits never change.

`test/ros/test_ros_conversions.py` checks the bytes against rclpy's
serialization of `observation_message` for random observations, frame ids
of one and two digits included.
"""

from __future__ import annotations

import struct
from typing import Any

import numpy as np
from builtin_interfaces.msg import Time

from sim_world.ros import cdr
from sim_world.ros.conversions import ScanGeometry, empty_observation
from swarm_contracts.ros.stamps import stamp

_TICK = struct.Struct("<Q")
_TICK_SENTINEL = 0xFEDC_BA98_7654_3210  # no run reaches this tick
_KIND_SENTINEL = bytes(range(201, 209))  # uint8[8]: values no kind or state takes
_STATE_SENTINEL = bytes(range(211, 219))


def _template(robot: int, geometry: ScanGeometry) -> cdr.Template:
    msg = empty_observation(robot, geometry)
    stamps, values = cdr.stamp_sentinels(), cdr.sentinels()
    (s1, n1), (s2, n2) = next(stamps), next(stamps)
    msg.header.stamp, msg.scan.header.stamp = Time(sec=s1, nanosec=n1), Time(sec=s2, nanosec=n2)
    msg.tick = _TICK_SENTINEL
    ranges = np.array([next(values) for _ in range(8)], dtype=np.float32)
    heading = np.array([next(values) for _ in range(8)], dtype=np.float32)
    pose = [next(values) for _ in range(3)]
    msg.scan.ranges = ranges.tolist()
    msg.kind = np.frombuffer(_KIND_SENTINEL, dtype=np.uint8)
    msg.neighbour_heading = heading
    msg.neighbour_state = np.frombuffer(_STATE_SENTINEL, dtype=np.uint8)
    msg.pose.x, msg.pose.y, msg.pose.theta = pose
    msg.carrying = True
    marks = {
        "stamp": cdr.STAMP.pack(s1, n1),
        "scan_stamp": cdr.STAMP.pack(s2, n2),
        "tick": _TICK.pack(_TICK_SENTINEL),
        "ranges": ranges.astype("<f4").tobytes(),
        "kind": _KIND_SENTINEL,
        "heading": heading.astype("<f4").tobytes(),
        "state": _STATE_SENTINEL,
        "pose": struct.pack("<3d", *pose),
    }
    template = cdr.Template(msg, marks)
    carrying = template.at["pose"] + 24  # a bool straight after the pose's three float64
    if template.buffer[carrying] != 1:
        raise ValueError("RobotObservation layout: carrying does not follow the pose")
    template.at["carrying"] = carrying
    return template


class ObservationBytes:
    """The serialized RobotObservation of each of `robots` robots, refilled per tick."""

    def __init__(self, robots: int, geometry: ScanGeometry) -> None:
        self.templates = [_template(i, geometry) for i in range(robots)]
        self.last: list[bytes] = [t.data() for t in self.templates]
        """Each robot's bytes of the latest tick (what a re-send publishes again)."""

    def fill(self, observation: Any) -> list[bytes]:
        """Rows 0..N-1 of a world `Observation` (the `observation_message` contract), as bytes."""
        now = stamp(float(observation.time))
        when = cdr.STAMP.pack(now.sec, now.nanosec)
        tick = _TICK.pack(int(observation.tick))
        ranges = np.ascontiguousarray(observation.ranges, dtype="<f4")
        kinds = np.ascontiguousarray(observation.kinds, dtype=np.uint8)
        heading = np.ascontiguousarray(observation.neighbour_heading, dtype="<f4")
        state = np.ascontiguousarray(observation.neighbour_state, dtype=np.uint8)
        pose = np.ascontiguousarray(observation.pose, dtype="<f8")
        carrying = np.asarray(observation.carrying, dtype=bool).tolist()
        out = self.last
        # written out field by field: a loop over a field table costs ~20 % more here
        for i, template in enumerate(self.templates):
            buffer, at = template.buffer, template.at
            a = at["stamp"]
            buffer[a : a + 8] = when
            a = at["scan_stamp"]
            buffer[a : a + 8] = when
            a = at["tick"]
            buffer[a : a + 8] = tick
            a = at["ranges"]
            buffer[a : a + 32] = ranges[i].tobytes()
            a = at["kind"]
            buffer[a : a + 8] = kinds[i].tobytes()
            a = at["heading"]
            buffer[a : a + 32] = heading[i].tobytes()
            a = at["state"]
            buffer[a : a + 8] = state[i].tobytes()
            a = at["pose"]
            buffer[a : a + 24] = pose[i].tobytes()
            buffer[at["carrying"]] = carrying[i]
            out[i] = bytes(buffer)
        return out
