"""The C learner on an ATmega328P at 16 MHz under simavr: memory and cycles (issue 16).

Builds ``firmware/`` (avr-gcc -Os), records a trace of a real run in fixed
mode (``python -m swarm_harness.firmware trace``: 36 robots, seeds 0 and 1,
3000 ticks, the default readings; or ``--trace FILE``), replays it on the
simulated part, and prints:

- flash and static SRAM (``avr-size``), the stack peak (stack painting), and
  static SRAM + stack against the 1.25 KB target;
- CPU cycles and ms per decision (``sl_decide``), worst case and median: all
  the trace's decisions, those with learning on, and the same trace with
  every sensor blocked (each D record's block_mask set to 255, so all eight
  learners choose an arm), against 5 ms;
- per update (``sl_learn``), worst and median, against 1 ms;
- the machine and the toolchain (avr-gcc, avr-libc, simavr).

The firmware counts cycles with Timer1 at clk/1 (overflows counted, its
own overhead subtracted); the runner checks them against the simulator's
cycle counter. ``--write`` also stores the figures in firmware/measured.json.

    python bench/bench_firmware.py [--trace FILE] [--write]
"""

from __future__ import annotations

import argparse
import datetime
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # this checkout first

from machine_info import describe, machine

from swarm_harness.firmware import build as firmware
from swarm_harness.firmware import trace

TARGETS = {"sram_plus_stack_bytes": 1280, "decision_ms": 5.0, "update_ms": 1.0}
MEASURED_JSON = firmware.FIRMWARE_DIR / "measured.json"
RECORDED = {"robots": 36, "seeds": (0, 1), "ticks": 3000}


def _first_line(cmd: list[str], stdin: str | None = None) -> str:
    try:
        done = subprocess.run(cmd, input=stdin, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    lines = [line for line in done.stdout.splitlines() if line and not line.startswith("#")]
    return lines[-1 if stdin else 0].strip() if lines else "unknown"


def toolchain() -> dict[str, str]:
    """Versions of avr-gcc, avr-libc (its version header), simavr (the Debian package), gcc."""
    libc = _first_line(
        ["avr-gcc", "-mmcu=atmega328p", "-E", "-P", "-"],
        "#include <avr/version.h>\n__AVR_LIBC_VERSION_STRING__\n",
    )

    def package(name: str) -> str:
        return _first_line(["dpkg-query", "-W", "-f", "${Version}", name])

    return {
        "avr-gcc": _first_line(["avr-gcc", "-dumpversion"]) + f" (gcc-avr {package('gcc-avr')})",
        "avr-libc": libc.strip('"') + f" (avr-libc {package('avr-libc')})",
        "simavr": package("simavr"),
        "gcc": _first_line(["cc", "-dumpfullversion"]),
    }


def _ms(cycles: float) -> float:
    return 1000 * cycles / firmware.F_CPU_HZ


def _stats(cycles: list[int]) -> dict[str, float]:
    return {
        "count": len(cycles),
        "worst_cycles": max(cycles),
        "median_cycles": statistics.median(cycles),
        "worst_ms": round(_ms(max(cycles)), 3),
        "median_ms": round(_ms(statistics.median(cycles)), 3),
    }


def _all_blocked(src: Path, dst: Path) -> Path:
    with open(src) as f, open(dst, "w") as out:
        for line in f:
            if line.startswith("D "):
                fields = line.split()
                fields[10] = "255"
                line = " ".join(fields) + "\n"
            out.write(line)
    return dst


def measure(trace_path: Path, work: Path) -> dict:
    """Every figure of the benchmark for one recorded trace."""
    run = firmware.run_avr(trace_path, work)
    blocked = firmware.run_avr(_all_blocked(trace_path, work / "blocked.txt"), work)
    if run.decisions != firmware.expected(trace_path):
        raise SystemExit("the AVR's decisions differ from the trace's: figures not valid")
    size = firmware.avr_size(work)
    stack = max(run.stack_peak, blocked.stack_peak)
    return {
        "flash_bytes": size["flash"],
        "static_sram_bytes": size["sram"],
        "learner_bytes": firmware.learner_bytes(work),
        "stack_peak_bytes": stack,
        "sram_plus_stack_bytes": size["sram"] + stack,
        "decision": _stats([c for _, _, c in run.decide_cycles]),
        "decision_learning": _stats([c for learning, _, c in run.decide_cycles if learning]),
        "decision_all_blocked": _stats([c for _, _, c in blocked.decide_cycles]),
        "update": _stats(run.learn_cycles + blocked.learn_cycles),
        "timer_vs_simulator_cycles_spread": max(run.marker_mismatch, blocked.marker_mismatch),
    }


def _verdict(value: float, target: float, unit: str) -> str:
    return f"target <= {target:g} {unit}: {'met' if value <= target else 'NOT met'}"


def report(fig: dict) -> str:
    """The printed figures."""
    lines = [
        f"flash {fig['flash_bytes']:,} B of 32 KB; static SRAM {fig['static_sram_bytes']} B "
        f"(sl_learner {fig['learner_bytes']} B); stack peak {fig['stack_peak_bytes']} B",
        f"static SRAM + stack {fig['sram_plus_stack_bytes']} B of 2 KB "
        f"({_verdict(fig['sram_plus_stack_bytes'], TARGETS['sram_plus_stack_bytes'], 'B')})",
    ]
    for key, name, target in (
        ("decision", "decision, all", "decision_ms"),
        ("decision_learning", "decision, learning on", "decision_ms"),
        ("decision_all_blocked", "decision, all blocked", "decision_ms"),
        ("update", "update", "update_ms"),
    ):
        s = fig[key]
        lines.append(
            f"{name:22s} n={s['count']:>6,d}  worst {s['worst_cycles']:>7,d} cycles "
            f"{s['worst_ms']:6.3f} ms  median {s['median_cycles']:>9,.0f} cycles "
            f"{s['median_ms']:6.3f} ms  ({_verdict(s['worst_ms'], TARGETS[target], 'ms')})"
        )
    lines.append(
        f"Timer1 against the simulator's cycle counter around the same calls: spread "
        f"{fig['timer_vs_simulator_cycles_spread']} cycles (at most one overflow "
        "interrupt served after the count was read)"
    )
    return "\n".join(lines)


def main(args: list[str] | None = None) -> int:
    """Build, record (unless --trace), run on the simulated ATmega328P, print."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trace", type=Path, help="a recorded trace (default: record one)")
    parser.add_argument("--write", action="store_true", help="store firmware/measured.json")
    opts = parser.parse_args(args)
    tools = toolchain()
    print(describe())
    print("toolchain: " + "; ".join(f"{k} {v}" for k, v in tools.items()))
    with tempfile.TemporaryDirectory(prefix="bench-firmware-") as tmp:
        work = Path(tmp)
        if opts.trace is None:
            path = trace.write(work / "trace.txt", trace.record(**RECORDED))
            source = (
                "python -m swarm_harness.firmware trace --robots 36 --seeds 0 1 --ticks 3000 "
                "(default readings)"
            )
        else:
            path, source = opts.trace, str(opts.trace)
        print(f"trace: {source}")
        fig = measure(path, work)
    print(report(fig))
    if opts.write:
        record = {
            "date": datetime.date.today().isoformat(),
            "command": "python bench/bench_firmware.py --write",
            "part": "ATmega328P at 16 MHz under simavr",
            "trace": source,
            "machine": machine()["cpu"],
            "toolchain": tools,
            "targets": TARGETS,
            **fig,
        }
        MEASURED_JSON.write_text(json.dumps(record, indent=2) + "\n")
        print(f"wrote {MEASURED_JSON.relative_to(firmware.FIRMWARE_DIR.parent)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
