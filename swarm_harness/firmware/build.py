"""Build and run the C learner of ``firmware/`` on a trace: host harness and AVR under simavr.

The C half of issue 16 (``firmware/README.md``): `build` runs ``make`` in
``firmware/``; `run_host` replays a trace file (docs/model.md, "Trace files")
through the host harness, `run_avr` through the ATmega328P firmware under
simavr, with the firmware's cycle counts per call and its stack peak.
Decisions are ``(action, votes)`` tuples in D-record order, the same shape as
`expected`, which reads the Python mode's results from the trace itself.

The toolchain (gcc, make, gcc-avr, avr-libc, simavr, libsimavr-dev) comes
from ``tools/setup.sh``; when a piece is missing, `require_toolchain` raises
`FirmwareError` naming it, so tests fail loudly instead of skipping.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

FIRMWARE_DIR = Path(__file__).resolve().parents[2] / "firmware"
F_CPU_HZ = 16_000_000
"""The ATmega328P's clock in the firmware build and the simulator."""

Decision = tuple[int, tuple[int, ...]]
"""(action, the 8 votes) of one D record."""

_DEBIAN_PACKAGES = "gcc-avr avr-libc binutils-avr simavr libsimavr-dev"


class FirmwareError(RuntimeError):
    """The toolchain is missing, a build failed or a harness rejected its input."""


@dataclass(frozen=True)
class AvrRun:
    """One trace replayed on the simulated ATmega328P at 16 MHz."""

    decisions: list[Decision]
    decide_cycles: list[tuple[int, int, int]]
    """Per D record: (learning, block_mask, CPU cycles of sl_decide, Timer1)."""
    learn_cycles: list[int]
    """Per L record: CPU cycles of sl_learn (Timer1)."""
    marker_mismatch: int
    """Largest |Timer1 - simulator cycle counter around the PORTB0 marker| - fixed offset."""
    stack_peak: int
    """Bytes of stack ever used since reset (stack painting)."""
    stack_at_call: int
    """Bytes of stack in use in main's loop, where the learner is called."""
    ram_free: int
    """Bytes of RAM above .bss painted at start-up (the room for the stack)."""


def _missing_tools(avr: bool) -> list[str]:
    tools = ["make", os.environ.get("CC", "cc")]
    if avr:
        tools += ["avr-gcc", "avr-size"]
    missing = [tool for tool in tools if shutil.which(tool) is None]
    if avr:
        if not Path("/usr/include/simavr/sim_avr.h").exists():
            missing.append("simavr headers (/usr/include/simavr)")
        if not Path("/usr/lib/avr/include/avr/io.h").exists() and shutil.which("avr-gcc"):
            missing.append("avr-libc (/usr/lib/avr/include)")
    return missing


def require_toolchain(avr: bool = True) -> None:
    """Raise `FirmwareError` naming every missing tool (the AVR ones when `avr`)."""
    if not (FIRMWARE_DIR / "Makefile").is_file():
        raise FirmwareError(f"no firmware sources at {FIRMWARE_DIR} (run from a source checkout)")
    missing = _missing_tools(avr)
    if missing:
        raise FirmwareError(
            f"firmware toolchain incomplete, missing: {', '.join(missing)}; "
            f"run tools/setup.sh or apt-get install {_DEBIAN_PACKAGES}"
        )


def build(targets: tuple[str, ...] = ("host",), build_dir: Path | None = None) -> Path:
    """Run ``make`` for `targets` (host, san, avr, runner, unit) and return the build dir."""
    require_toolchain(avr=any(t in ("avr", "runner") for t in targets))
    out = Path(build_dir) if build_dir is not None else FIRMWARE_DIR / "build"
    cmd = ["make", "--no-print-directory", "-C", str(FIRMWARE_DIR), f"BUILD={out.resolve()}"]
    done = subprocess.run([*cmd, *targets], capture_output=True, text=True)
    if done.returncode != 0:
        raise FirmwareError(f"make {' '.join(targets)} failed:\n{done.stdout}{done.stderr}")
    return out


def expected(trace_path: str | Path) -> list[Decision]:
    """The Python mode's (action, votes) from the trace's D records."""
    out = []
    with open(trace_path) as f:
        for line in f:
            if line.startswith("D "):
                fields = [int(v) for v in line.split()[1:]]
                out.append((fields[10], tuple(fields[11:19])))
    return out


def _parse_decisions(text: str) -> list[Decision]:
    out = []
    for line in text.splitlines():
        fields = [int(v) for v in line.split()]
        out.append((fields[0], tuple(fields[1:9])))
    return out


def _run(cmd: list[str], trace_path: str | Path) -> subprocess.CompletedProcess:
    with open(trace_path) as trace:
        done = subprocess.run(cmd, stdin=trace, capture_output=True, text=True)
    if done.returncode != 0 or done.stderr.strip():
        raise FirmwareError(f"{Path(cmd[0]).name} exit {done.returncode}:\n{done.stderr}")
    return done


def run_host(
    trace_path: str | Path, build_dir: Path | None = None, sanitized: bool = False
) -> list[Decision]:
    """Replay a trace through the host build (UBSan + ASan build when `sanitized`)."""
    target = "san" if sanitized else "host"
    binary = build((target,), build_dir) / ("harness_host_san" if sanitized else "harness_host")
    return _parse_decisions(_run([str(binary)], trace_path).stdout)


def run_avr(trace_path: str | Path, build_dir: Path | None = None) -> AvrRun:
    """Replay a trace through the ATmega328P firmware under simavr, with its measurements."""
    out = build(("avr", "runner"), build_dir)
    measure = out / f"measure-{os.getpid()}.txt"
    cmd = [str(out / "simavr_runner"), "-m", str(measure), str(out / "firmware.elf")]
    done = _run(cmd, trace_path)
    lines = [line.split() for line in measure.read_text().splitlines()]
    measure.unlink()
    decide = [(int(f[1]), int(f[2]), int(f[3])) for f in lines if f[0] == "D"]
    offsets = [int(f[4]) - int(f[3]) for f in lines if f[0] == "D"]
    offsets += [int(f[2]) - int(f[1]) for f in lines if f[0] == "L"]
    report = next(f for f in lines if f[0] == "S")
    return AvrRun(
        decisions=_parse_decisions(done.stdout),
        decide_cycles=decide,
        learn_cycles=[int(f[1]) for f in lines if f[0] == "L"],
        marker_mismatch=max(offsets) - min(offsets) if offsets else 0,
        stack_peak=int(report[1]),
        stack_at_call=int(report[2]),
        ram_free=int(report[4]),
    )


def avr_size(build_dir: Path | None = None) -> dict[str, int]:
    """Flash and static SRAM of the firmware from ``avr-size``: text, data, bss, flash, sram."""
    out = build(("avr",), build_dir)
    done = subprocess.run(
        ["avr-size", "-B", str(out / "firmware.elf")], capture_output=True, text=True, check=True
    )
    text, data, bss = (int(v) for v in done.stdout.splitlines()[1].split()[:3])
    return {"text": text, "data": data, "bss": bss, "flash": text + data, "sram": data + bss}


def learner_bytes(build_dir: Path | None = None) -> int:
    """sizeof(sl_learner) on the AVR, from the ELF's symbol table (the firmware's `learner`)."""
    out = build(("avr",), build_dir)
    done = subprocess.run(
        ["avr-nm", "-S", str(out / "firmware.elf")], capture_output=True, text=True, check=True
    )
    match = re.search(r"^[0-9a-f]+ ([0-9a-f]+) b learner$", done.stdout, re.MULTILINE)
    if match is None:
        raise FirmwareError("no 'learner' symbol in firmware.elf")
    return int(match.group(1), 16)
