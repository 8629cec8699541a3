"""Message time stamps from simulated seconds and back: one rounding for both nodes."""

from __future__ import annotations

from builtin_interfaces.msg import Time


def stamp(seconds: float) -> Time:
    """A ROS time from simulated seconds (non-negative)."""
    nanos = round(seconds * 1e9)
    return Time(sec=nanos // 1_000_000_000, nanosec=nanos % 1_000_000_000)


def seconds(time: Time) -> float:
    """Simulated seconds from a ROS time."""
    return time.sec + time.nanosec * 1e-9
