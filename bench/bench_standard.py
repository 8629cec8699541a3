"""What the standard topics cost: the same run with and without them, side by side.

``python bench/bench_standard.py [--robots 4 16 36] [--duration 60] [--repeat 2] [--record]``

For each N it launches the swarm (hosted: all robots in one process, the
layout where the arena's own work matters most) with the standard topics on
(scan, odom, /tf, /diagnostics; the default) and off (``--no-standard``),
alternating, and prints the arena's ticks per wall second of each (best of
``--repeat``) and the ratio. With ``--record`` the recorder runs too, so
every standard message is also built, sent and written into the bag (without
it, nobody subscribes and the arena builds none of them). Re-runs itself in
a private network namespace when not in one.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from machine_info import describe  # noqa: E402

from swarm_rl.ros import processes  # noqa: E402


def run(robots: int, duration: float, standard: bool, record: bool, out: Path) -> float:
    """One launched run; the arena's ticks per wall second."""
    argv = [sys.executable, "-m", "launch_scripts.swarm", "--robots", str(robots), "--hosted",
            "--duration", str(duration), "--out", str(out), "--quiet", "--seed", "1"]  # fmt: skip
    argv += [] if standard else ["--no-standard"]
    argv += [] if record else ["--no-record"]
    done = subprocess.run(argv, cwd=ROOT, env=processes.child_environment(),
                          capture_output=True, text=True, check=False)  # fmt: skip
    if done.returncode != 0:
        raise RuntimeError(done.stdout[-2000:] + done.stderr[-2000:])
    summary = json.loads((out / "arena_summary.json").read_text())
    return summary["ticks"] / summary["wall_seconds"]


def main() -> None:
    """Run every N both ways and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robots", type=int, nargs="+", default=[4, 16, 36])
    parser.add_argument("--duration", type=float, default=60.0, help="simulated s per run")
    parser.add_argument("--repeat", type=int, default=2, help="runs of each, alternating")
    parser.add_argument("--record", action="store_true", help="with the recorder")
    options = parser.parse_args()
    if not processes.network_isolated():
        inner = " ".join([sys.executable, *sys.argv])
        isolated = ["unshare", "--net", "bash", "-c", f"ip link set lo up && exec {inner}"]
        raise SystemExit(subprocess.call(isolated))
    print(describe())
    print("$", " ".join(["python", *sys.argv]))
    with tempfile.TemporaryDirectory() as tmp:
        for robots in options.robots:
            rates: dict[bool, list[float]] = {True: [], False: []}
            for repeat in range(options.repeat):
                for standard in (True, False):
                    out = Path(tmp) / f"{robots}_{standard}_{repeat}"
                    rates[standard].append(run(robots, options.duration, standard,
                                               options.record, out))  # fmt: skip
            on, off = max(rates[True]), max(rates[False])
            print(f"N={robots:3d} hosted{' +recorder' if options.record else ''}: standard on "
                  f"{on:7.1f} ticks/s, off {off:7.1f} ticks/s, on/off {on / off:5.0%} "
                  f"(all runs: on {[round(r) for r in rates[True]]}, "
                  f"off {[round(r) for r in rates[False]]})", flush=True)  # fmt: skip
    print("load after:", Path("/proc/loadavg").read_text().strip())


if __name__ == "__main__":
    main()
