"""Serialized messages patched in place: the fast path of the standard topics.

A message whose layout never changes from tick to tick (fixed frame ids,
fixed-length arrays) is serialized once by rclpy, with sentinel values in
the fields that change; each sentinel's bytes are found in the result, and
from then on those bytes are overwritten with `struct.pack_into` and the
buffer is published as it is (rclpy's ``Publisher.publish`` takes
serialized bytes). A tick then costs no Python-to-C message conversion:
about a third of the CPU time of building and publishing the message
objects (docs/benchmarks.md). `test/ros/test_ros_standard.py` checks the bytes
against rclpy's serialization of the same message.
"""

from __future__ import annotations

import itertools
import struct
from collections.abc import Iterator
from typing import Any

from rclpy.serialization import serialize_message

STAMP = struct.Struct("<iI")  # builtin_interfaces/Time: int32 sec, uint32 nanosec
PAIR = struct.Struct("<dd")  # two float64 fields in a row
ONE = struct.Struct("<d")


def sentinels() -> Iterator[float]:
    """Distinct float64 values no real field holds (exact in float32 too)."""
    return (-1.0e6 - 0.5 * k for k in itertools.count(1))


def stamp_sentinels() -> Iterator[tuple[int, int]]:
    """Distinct (sec, nanosec) stamps no run reaches (year 2033 and later)."""
    return ((2_000_000_000 + k, 987_654_321) for k in itertools.count(1))


class Template:
    """The CDR bytes of `msg` and where its sentinel fields are.

    `marks` maps a name to the packed bytes of a sentinel set in `msg`; each
    must occur exactly once in the serialized message (ValueError otherwise).
    Little-endian CDR only (the encapsulation rclpy writes on x86 and ARM).
    """

    def __init__(self, msg: Any, marks: dict[str, bytes]) -> None:
        data = serialize_message(msg)
        if data[:2] != b"\x00\x01":
            raise ValueError(f"not little-endian plain CDR: encapsulation {data[:2]!r}")
        self.buffer = bytearray(data)
        self.at: dict[str, int] = {}
        for name, packed in marks.items():
            first = data.find(packed)
            if first < 0 or data.find(packed, first + 1) >= 0:
                raise ValueError(f"{name}: its sentinel is not in the message exactly once")
            self.at[name] = first

    def set(self, layout: struct.Struct, name: str, *values: Any) -> None:
        """Overwrite field(s) `name` with `values`, packed as `layout`."""
        layout.pack_into(self.buffer, self.at[name], *values)

    def put(self, name: str, raw: bytes) -> None:
        """Overwrite the bytes at field `name` with `raw` (already packed)."""
        start = self.at[name]
        self.buffer[start : start + len(raw)] = raw

    def data(self) -> bytes:
        """The serialized message as it is now (a copy, safe to publish)."""
        return bytes(self.buffer)
