"""Robot-steps per second of the world core (robots x ticks / wall second).

Cases: one world of N = 4, 16, 36, 100 robots, and 20 worlds of 36 robots
stepped as one `WorldBatch`. The controller is a trivial random walk (top
speed, a new random turn rate for a tenth of the robots each tick); its cost
is included. Each case runs `--repeats` times after a warm-up; the best and
the median are printed, with the machine, the load and the command line.

    python bench/bench_world.py [--arena arena1] [--ticks 2000] [--repeats 3] [--threads 1]
                                [--substeps N] [--readings]

``--readings`` runs the 1 x 36 and 20 x 36 cases side by side for the default
world and each world reading (docs/model.md, "World readings"), with the tick's
cost relative to the default.

``--backend argos`` runs one world of N = 4, 16, 36 robots side by side on
the pymunk world (its substeps) and on ARGoS (world.backend: argos) at its
default 10 dynamics2d iterations and at 3, with each tick's cost relative to
pymunk's; each ARGoS case runs in a child process of its own (ARGoS loads one
experiment per process), in-process there. ``--robots N`` runs only the
one-world case of N robots.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # this checkout first

from machine_info import describe

from sim_world import Command, load_world_config
from sim_world.backend import make_world_batch
from sim_world.physics import ArenaSpace
from sim_world.placement import start_poses
from swarm_contracts.configio import with_overrides
from swarm_contracts.seeding import world_rng

TARGETS = {(1, 36): 150_000, (20, 36): 350_000}  # robot-steps/s on the 2-core machine
READINGS = [
    (
        "previous world (sector, no push; the reference)",
        {"sensor.model": "sector", "physics.push": False},
    ),
    ("default (argos, push)", {}),
    ("sector sensor, push", {"sensor.model": "sector"}),
    ("argos sensor, no push", {"physics.push": False}),
    ("default + body_scale=2.6165", {"body_scale": 2.6165}),
]
"""Each world reading against the first (the world before issue 11), side by side."""


def run_case(config, robots: int, worlds: int, ticks: int, seed: int) -> tuple[float, float]:
    """Wall and CPU seconds for `ticks` ticks of `worlds` worlds of `robots` robots."""
    batch = make_world_batch(config, robots, worlds)
    batch.reset(seeds=[seed + w for w in range(worlds)])
    rows = robots * worlds
    rng = np.random.default_rng(seed)
    speed = np.full(rows, config.robot.max_linear)
    led = np.ones(rows, dtype=np.uint8)
    turn = np.zeros(rows)
    start, cpu = time.perf_counter(), time.process_time()
    for _ in range(ticks):
        change = rng.random(rows) < 0.1
        turn = np.where(change, rng.uniform(-2.0, 2.0, rows), turn)
        batch.step(Command(speed, turn, led))
    return time.perf_counter() - start, time.process_time() - cpu


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--arena", default="arena1", help="arena name in world.yaml")
    parser.add_argument("--ticks", type=int, default=2000, help="ticks per single-world run")
    parser.add_argument("--batch-ticks", type=int, default=300, help="ticks per batched run")
    parser.add_argument("--repeats", type=int, default=3, help="timed runs per case")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--threads", type=int, default=1, help="physics.threads for the batched case"
    )
    parser.add_argument(
        "--substeps", type=int, help="override physics.substeps (default: the YAML's)"
    )
    parser.add_argument(
        "--readings",
        action="store_true",
        help="each world reading against the previous world, side by side",
    )
    parser.add_argument(
        "--backend",
        choices=("pymunk", "argos"),
        default="pymunk",
        help="argos: pymunk and ARGoS side by side (module docstring)",
    )
    parser.add_argument("--robots", type=int, help="only the one-world case of N robots")
    parser.add_argument("--row-only", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if min(args.ticks, args.batch_ticks, args.repeats) < 1:
        parser.error("--ticks, --batch-ticks and --repeats must be positive")
    config = load_world_config(arena=args.arena)
    if args.substeps is not None:
        config = with_overrides(config, {"physics.substeps": args.substeps}, "--substeps")
    batched = with_overrides(config, {"physics.threads": args.threads}, "--threads")
    if args.row_only:  # a child of compare_backends: one case of the --backend world
        case = with_overrides(config, {"backend": args.backend}, "--backend")
        print(_row(case, 1, args.robots, args.ticks, args)[0], flush=True)
        return 0
    print(describe())
    try:
        head = subprocess.run(["uptime"], capture_output=True, text=True, check=False)
        print("uptime:", head.stdout.strip())
    except OSError:
        pass
    print(
        f"arena {args.arena}, physics substeps {config.physics.substeps}, dt {config.dt} s, "
        f"batched case with physics.threads {args.threads}"
    )
    print("robot-steps per wall second (best and median of the repeats), per CPU second (best)")
    print(
        f"{'worlds':>6} {'robots':>6} {'ticks':>6} {'best/s':>10} {'median/s':>10} "
        f"{'CPU/s':>10} {'us/tick':>8}"
    )
    if args.readings:
        return compare_readings(config, batched, args)
    if args.backend == "argos":
        return compare_backends(config, args)
    cases = [(1, n, args.ticks) for n in (4, 16, 36, 100)] + [(20, 36, args.batch_ticks)]
    if args.robots is not None:
        cases = [(1, args.robots, args.ticks)]
    for worlds, robots, ticks in cases:
        case = batched if worlds > 1 else config
        print(_row(case, worlds, robots, ticks, args)[0], flush=True)
    print(
        "physics alone (Chipmunk + state in/out), 1 world x 36: "
        f"{physics_only(config):.0f} us/tick"
    )
    return 0


def _row(
    config, worlds: int, robots: int, ticks: int, args, default: float | None = None
) -> tuple[str, float]:
    """One table row for the case and its best us/tick; with `default` (us/tick), the
    row ends with the cost relative to it."""
    run_case(config, robots, worlds, max(ticks // 10, 10), args.seed)  # warm-up
    runs = [run_case(config, robots, worlds, ticks, args.seed) for _ in range(args.repeats)]
    times = [wall for wall, _ in runs]
    steps = robots * worlds * ticks
    best, median = steps / min(times), steps / statistics.median(times)
    per_cpu = steps / min(cpu for _, cpu in runs)
    tick = 1e6 * min(times) / ticks
    target = TARGETS.get((worlds, robots))
    note = f"  (target {target:,})" if target and default is None else ""
    if default is not None:
        note = f"  x{tick / default:.2f}"
    row = (
        f"{worlds:>6} {robots:>6} {ticks:>6} {best:>10,.0f} {median:>10,.0f} "
        f"{per_cpu:>10,.0f} {tick:>8.0f}{note}"
    )
    return row, tick


def compare_readings(config, batched, args) -> int:
    """The 1 x 36 and 20 x 36 cases for the default and each reading, side by side."""
    defaults: dict[int, float] = {}
    for name, overrides in READINGS:
        print(f"-- {name}", flush=True)
        for worlds, ticks in ((1, args.ticks), (20, args.batch_ticks)):
            case = with_overrides(batched if worlds > 1 else config, overrides, name)
            row, tick = _row(case, worlds, 36, ticks, args, defaults.get(worlds))
            defaults.setdefault(worlds, tick)
            print(row, flush=True)
    return 0


def compare_backends(config, args) -> int:
    """One world of 4, 16, 36 robots: pymunk, then ARGoS at 10 and 3 iterations (children)."""
    for robots in (4, 16, 36):
        print(f"-- {robots} robots: pymunk (substeps {config.physics.substeps}), "
              "ARGoS (10 iterations), ARGoS (3 iterations)", flush=True)  # fmt: skip
        row, _ = _row(config, 1, robots, args.ticks, args)
        print(row, flush=True)
        for iterations in (10, 3):
            command = [sys.executable, __file__, "--row-only", "--backend", "argos",
                       "--robots", str(robots), "--substeps", str(iterations),
                       "--arena", args.arena, "--ticks", str(args.ticks),
                       "--repeats", str(args.repeats), "--seed", str(args.seed)]  # fmt: skip
            child = subprocess.run(command, capture_output=True, text=True, check=False)
            if child.returncode != 0:
                print(child.stderr.strip().splitlines()[-1], file=sys.stderr)
                return 1
            print(child.stdout.rstrip(), flush=True)
    return 0


def physics_only(config, robots: int = 36, ticks: int = 2000) -> float:
    """Microseconds per tick of `ArenaSpace.step` alone, robots driving straight at top speed."""
    poses = start_poses(config, robots, world_rng(0))
    arena = ArenaSpace(config, poses)
    arena.drive[:robots, 0] = config.robot.max_linear * np.cos(poses[:, 2])
    arena.drive[:robots, 1] = config.robot.max_linear * np.sin(poses[:, 2])
    out = np.empty((robots, 3))
    start = time.perf_counter()
    for _ in range(ticks):
        arena.step(out)
    return 1e6 * (time.perf_counter() - start) / ticks


if __name__ == "__main__":
    sys.exit(main())
