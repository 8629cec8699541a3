"""Memory accounting: stored states and bytes of learner state per robot, against Table 1.

``python -m swarm_rl.memory`` prints, per method and state representation,
the number of stored states, the table entries, the bytes this
implementation keeps per robot (float64 values, int64 counts) and the bytes
of a compact embedded layout (4-byte values, 2-byte counts), then what
fraction of each robot's RAM in the paper's Table 1 the compact layout
needs. Every registered method's `layouts()` gives the shapes, from its
learners' own `table_shapes`, so the figures follow the code; the 9^8-state
full extended learners are computed from the same shapes without being
allocated.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import numpy as np

from . import registry

# The paper's Table 1: robot -> RAM, bytes (Arduino Robot: 2.5 KB per board).
TABLE_1_RAM = {
    "e-puck2": 192 * 1024,
    "Elisa-3": 8 * 1024,
    "Pololu 3pi": 2 * 1024,
    "Krembot": 128 * 1024,
    "Arduino Robot": int(2.5 * 1024),
    "Kilobot": 32 * 1024,
}
_COMPACT = {"f": 4, "i": 2}  # bytes per value (float) and per count (int) embedded


@dataclass(frozen=True)
class MemoryRow:
    """One method and state representation's learner state per robot."""

    method: str
    state: str
    states: int
    """Stored states (over all of the robot's learners)."""
    entries: int
    """Table entries (values and counts)."""
    bytes_here: int
    """Bytes per robot in this implementation."""
    bytes_compact: int
    """Bytes per robot with 4-byte values and 2-byte counts."""
    implemented: bool
    """False for layouts this project does not run (the 9^8-state full learners)."""


def _row(method: str, state: str, layout: object) -> MemoryRow:
    entries = here = compact = 0
    for shape, dtype in layout.shapes.values():
        size = int(np.prod(shape[1:], dtype=np.int64))  # per robot
        entries += size
        here += size * dtype.itemsize
        # an exact layout (fixed point) already has the embedded widths
        compact += size * (dtype.itemsize if layout.exact else _COMPACT[dtype.kind])
    return MemoryRow(method, state, layout.states, entries, here, compact, layout.implemented)


def rows() -> list[MemoryRow]:
    """The accounting for every registered method and state representation
    (a method without a learner: one row, state "none"; a method's `variants`
    add rows, state e.g. "binary/fixed")."""
    out = []
    for method in registry.methods():
        for variant in (None, *method.variants):
            layouts = method.layouts(variant) if variant else method.layouts()  # old signature too
            for state, layout in layouts.items():
                shown = state if method.learns else "none"
                shown += f"/{variant}" if variant else ""  # e.g. binary/fixed
                out.append(_row(method.name, shown, layout))
    return out


def _size(n: int) -> str:
    for unit, scale in (("GB", 1024**3), ("MB", 1024**2), ("KB", 1024)):
        if n >= scale:
            return f"{n / scale:.1f} {unit}"
    return f"{n} B"


def report() -> str:
    """The printed table."""
    lines = [
        "Learner state per robot (this implementation: float64 values, int64 counts;",
        "compact: 4-byte values, 2-byte counts), against the RAM of the paper's Table 1.",
        "",
        f"{'method':24s} {'state':14s} {'states':>11s} {'entries':>12s} "
        f"{'bytes here':>11s} {'compact':>10s}",
    ]
    table = rows()
    for r in table:
        note = "" if r.implemented else "  (not run: too large)"
        lines.append(
            f"{r.method:24s} {r.state:14s} {r.states:>11,d} {r.entries:>12,d} "
            f"{_size(r.bytes_here):>11s} {_size(r.bytes_compact):>10s}{note}"
        )
    lines += ["", "Share of each robot's RAM taken by the compact layout (>100%: does not fit):"]
    lines.append(f"{'method':24s} {'state':14s} " + " ".join(f"{n:>13s}" for n in TABLE_1_RAM))
    lines.append(f"{'':39s}" + " ".join(f"{_size(v):>13s}" for v in TABLE_1_RAM.values()))
    for r in table:
        if r.bytes_compact == 0:
            continue
        shares = " ".join(f"{100 * r.bytes_compact / v:>12.1f}%" for v in TABLE_1_RAM.values())
        lines.append(f"{r.method:24s} {r.state:14s} {shares}")
    return "\n".join(lines)


def main(args: list[str] | None = None) -> int:
    """Print the memory accounting."""
    parser = argparse.ArgumentParser(prog="python -m swarm_rl.memory", description=__doc__)
    parser.parse_args(args)
    print(report())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
