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

Table 1 lists RAM only; `TABLE_1_FLASH` adds each controller's program
flash from its datasheet, stated separately (the Kilobot's "32 KB" in Table
1 is its ATmega328's flash; its SRAM is 2 KB). Beside the estimates, the
figures measured on the C learner (``firmware/``) built for an ATmega328P
and run under simavr, from ``firmware/measured.json`` (written by
``python bench/bench_firmware.py --write``).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import registry

# The paper's Table 1: robot -> RAM, bytes (Arduino Robot: 2.5 KB per board). The Kilobot's
# ATmega328 has 2 KB of SRAM; Table 1's "32 KB" is that part's flash (issue 16).
TABLE_1_RAM = {
    "e-puck2": 192 * 1024,
    "Elisa-3": 8 * 1024,
    "Pololu 3pi": 2 * 1024,
    "Krembot": 128 * 1024,
    "Arduino Robot": int(2.5 * 1024),
    "Kilobot": 2 * 1024,
}
# Program flash of the same controllers (datasheets): STM32F407 1 MB, ATmega2560 256 KB,
# ATmega328(P) 32 KB, the Photon's STM32F205 1 MB, ATmega32u4 32 KB per board.
TABLE_1_FLASH = {
    "e-puck2": 1024 * 1024,
    "Elisa-3": 256 * 1024,
    "Pololu 3pi": 32 * 1024,
    "Krembot": 1024 * 1024,
    "Arduino Robot": 32 * 1024,
    "Kilobot": 32 * 1024,
}
MEASURED_AVR = Path(__file__).resolve().parent.parent / "firmware" / "measured.json"
"""The C learner's figures on an ATmega328P under simavr (bench/bench_firmware.py --write)."""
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
        "*/fixed: ucb.arithmetic fixed, stored as a microcontroller keeps it (int32 values,",
        "uint16 counts, the bonus statistics and the PCG32 state: docs/model.md).",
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


def measured_avr(path: Path = MEASURED_AVR) -> dict | None:
    """The measured ATmega328P figures (firmware/measured.json), None if not recorded."""
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None


def measured_report(measured: dict | None) -> list[str]:
    """Lines comparing the measured AVR build with the estimate and the robots' RAM and flash."""
    if measured is None:
        return ["", "No measured AVR figures (python bench/bench_firmware.py --write)."]
    fixed = [r for r in rows() if (r.method, r.state) == ("modular", "binary/fixed")]
    estimate = fixed[0] if fixed else None
    ram = measured["sram_plus_stack_bytes"]
    flash = measured["flash_bytes"]
    tools = measured["toolchain"]
    lines = [
        "",
        f"Measured: modular binary/fixed in C (firmware/), {measured['part']}",
        f"  ({measured['date']}; avr-gcc {tools['avr-gcc']}; simavr {tools['simavr']}):",
        f"  learner state (sizeof sl_learner)  {measured['learner_bytes']:>6,d} B"
        + (f"   (estimate above: {estimate.bytes_compact:,d} B)" if estimate else ""),
        f"  RAM:   static SRAM {measured['static_sram_bytes']:,d} B + stack peak "
        f"{measured['stack_peak_bytes']:,d} B = {ram:,d} B",
        f"  flash: {flash:,d} B (code and the ln and 1/sqrt tables)",
        f"  decision {measured['decision']['median_ms']:.2f} ms typical, "
        f"{measured['decision_all_blocked']['worst_ms']:.2f} ms worst (all sensors blocked); "
        f"update {measured['update']['worst_ms']:.2f} ms worst (16 MHz)",
        "",
        f"{'':13s}" + " ".join(f"{n:>13s}" for n in TABLE_1_RAM),
        f"{'RAM':13s}" + " ".join(f"{_size(v):>13s}" for v in TABLE_1_RAM.values()),
        f"{'  measured':13s}" + " ".join(f"{100 * ram / v:>12.1f}%" for v in TABLE_1_RAM.values()),
        f"{'flash':13s}" + " ".join(f"{_size(v):>13s}" for v in TABLE_1_FLASH.values()),
        f"{'  measured':13s}"
        + " ".join(f"{100 * flash / v:>12.1f}%" for v in TABLE_1_FLASH.values()),
    ]
    return lines


def main(args: list[str] | None = None) -> int:
    """Print the memory accounting."""
    parser = argparse.ArgumentParser(prog="python -m swarm_rl.memory", description=__doc__)
    parser.parse_args(args)
    print(report())
    print("\n".join(measured_report(measured_avr())))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
