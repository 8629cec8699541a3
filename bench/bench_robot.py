"""Benchmark of the robot core (swarm_rl), alone and driving the world.

Prints, with the command line and the machine:

1. robot core alone: `RobotBatch.act` replaying recorded observations of a
   world of 36 robots (1 world, and --worlds worlds batched), robot-steps/s;
2. world + robots in one process (WorldBatch + RobotBatch, modular,
   learning), robot-steps/s, and the robots' share of the time;
3. 12 simulated hours of learning with 36 robots (one world): measured over
   --ticks ticks and projected, or run in full with --full-12h (alone:
   --twelve-hours-only), then the world alone replaying the same commands,
   side by side: the ratio of their CPU times (target: at most 1.4);
4. scaling, one world of N = 1, 4, 16, 36 robots: world + robots, then the
   world alone replaying the same commands (the same world work), side by
   side in one run: CPU us per tick of each, the robot core's share of the
   world's tick, the ratio of the robot-steps/s, and a least-squares split
   of the world + robots tick into a fixed cost and a cost per robot;
5. the modular method's ``ucb.arithmetic: float`` against ``fixed`` (issue 16),
   side by side in one run, --worlds worlds of 36 robots batched, learning:
   robot-steps/s of world + robots (a sweep's work) and of the robot core
   alone (recorded observations), the best of 3 alternating repeats, and the
   ratio fixed / float (target: at least 0.90);
6. the robot core's numpy path against its compiled path (issue 15), side by
   side in one run: the robot core alone on recorded observations of 1 world
   and of --worlds worlds of 36 robots, and one robot's `act` timed alone (a
   ROS controller: row 0 of a 36-robot world), CPU us per tick, the best of 3
   alternating repeats.

Parts 1-5 run the core `--core` picks (auto: compiled where the method has it).

``--backend argos`` runs part 4 only, side by side for N = 4, 16, 36: the pymunk
world, then ARGoS (world.backend: argos) at its default 10 dynamics2d
iterations and at 3, each ARGoS case in a child process of its own (ARGoS
loads one experiment per process). ``--counts`` and ``--substeps`` pick part
4's robot counts and the world's physics.substeps.

Usage: python bench/bench_robot.py [--method modular] [--worlds 20] [--ticks 3000]
       [--core auto|compiled|python] [--scaling-only | --arithmetic-only | --cores-only]
"""

from __future__ import annotations

import argparse
import functools
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


from machine_info import describe

from sim_world import load_world_config
from sim_world.backend import make_world_batch
from swarm_contracts.configio import with_overrides
from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch
from swarm_rl.testing import select_rows

ROBOTS = 36
CORE = "auto"  # --core
TWELVE_HOURS = 12 * 3600 * 10  # ticks at 10 Hz
WORLD: dict = {}  # world settings from --backend and --substeps


def setup(
    method: str,
    arena: str,
    worlds: int,
    learning: bool = True,
    robots: int = ROBOTS,
    settings: dict | None = None,
):
    world_config = with_overrides(load_world_config(arena=arena), WORLD, "command line")
    geometry = ArenaGeometry.from_arena(world_config.arena)
    config = with_overrides(RobotConfig(), {"method.name": method, **(settings or {})})
    world = make_world_batch(world_config, robots, worlds)
    seeds = list(range(worlds))
    obs, _ = world.reset(seeds=seeds)
    batch = RobotBatch.for_worlds(
        config, geometry, seeds, robots, dt=world_config.dt, learning=learning, core=CORE
    )
    return world, batch, obs, config, geometry, seeds


def scaling(
    method: str, arena: str, ticks: int, counts=(1, 4, 16, 36), header: bool = True
) -> None:
    """Part 4 (module docstring)."""
    if header:
        print(f"scaling, {method}, 1 world, {ticks} ticks (CPU time):")
        print("     N  world+robots us/tick  world us/tick  robots us/tick  robot share of world "
              "tick  robot-steps/s world+robots / world")  # fmt: skip
    totals = []
    for n in counts:
        world, robots, obs, *_ = setup(method, arena, 1, robots=n)
        commands = []
        warm = ticks // 10  # untimed first ticks (caches, first stages)
        for _ in range(warm):
            commands.append(robots.act(obs))
            obs, _ = world.step(commands[-1])
        robot_cpu, cpu = 0.0, time.process_time()
        for _ in range(ticks):
            start = time.process_time()
            command = robots.act(obs)
            robot_cpu += time.process_time() - start
            commands.append(command)
            obs, _ = world.step(command)
        both = time.process_time() - cpu
        replay, *_ = setup(method, arena, 1, robots=n)
        for command in commands[:warm]:
            replay.step(command)
        cpu = time.process_time()
        for command in commands[warm:]:
            replay.step(command)
        alone = time.process_time() - cpu
        totals.append(both / ticks * 1e6)
        print(
            f"{n:6d}  {both / ticks * 1e6:20.0f}  {alone / ticks * 1e6:13.0f}  "
            f"{robot_cpu / ticks * 1e6:14.0f}  {robot_cpu / alone:25.0%}"
            f"  {n * ticks / both:,.0f} / {n * ticks / alone:,.0f} = {alone / both:.2f}"
        )
    if len(counts) > 1:
        slope, intercept = np.polyfit(np.array(counts, dtype=float), np.array(totals), 1)
        print(f"world + robots per tick: {intercept:.0f} us fixed + {slope:.1f} us per robot")


def side_by_side(opts) -> int:
    """--backend argos: part 4 for N = 4, 16, 36 on pymunk, ARGoS at 10 and at 3 iterations."""
    import subprocess

    print(f"world + robots ({opts.method}, learning) and the world alone, 1 world, "
          f"{opts.ticks} ticks (CPU time), pymunk against ARGoS:")  # fmt: skip
    print("     N  world+robots us/tick  world us/tick  robots us/tick  robot share of world "
          "tick  robot-steps/s world+robots / world")  # fmt: skip
    for n in (4, 16, 36):
        print(f"-- pymunk (substeps {load_world_config().physics.substeps})", flush=True)
        scaling(opts.method, opts.arena, opts.ticks, (n,), header=False)
        for iterations in (10, 3):
            print(f"-- ARGoS ({iterations} iterations)", flush=True)
            command = [sys.executable, __file__, "--child", "--backend", "argos",
                       "--substeps", str(iterations), "--counts", str(n), "--method",
                       opts.method, "--arena", opts.arena, "--ticks", str(opts.ticks)]  # fmt: skip
            child = subprocess.run(command, capture_output=True, text=True, check=False)
            if child.returncode != 0:
                print(child.stderr.strip().splitlines()[-1], file=sys.stderr)
                return 1
            print(child.stdout.rstrip(), flush=True)
    return 0


def run(world, robots, obs, ticks: int) -> tuple[float, float, float]:
    """(wall s, CPU s, robots' CPU s) for `ticks` ticks of world + robots."""
    robot_time = 0.0
    wall, cpu = time.perf_counter(), time.process_time()
    for _ in range(ticks):
        start = time.process_time()
        command = robots.act(obs)
        robot_time += time.process_time() - start
        obs, _ = world.step(command)
    return time.perf_counter() - wall, time.process_time() - cpu, robot_time


def twelve_hours(method: str, arena: str, ticks: int = TWELVE_HOURS) -> None:
    """12 simulated hours of world + 36 learning robots, then the world alone replaying them.

    The replay steps a world reset alike through the very commands the
    robots gave (kept in arrays, 17 bytes per robot and tick), so both runs
    do the same world work; printed: the CPU s of each and their ratio.
    """
    from swarm_contracts.types import Command

    world, robots, obs, *_ = setup(method, arena, 1)
    linear, angular = np.empty((ticks, ROBOTS)), np.empty((ticks, ROBOTS))
    led = np.empty((ticks, ROBOTS), dtype=np.uint8)
    wall, cpu = time.perf_counter(), time.process_time()
    for k in range(ticks):
        command = robots.act(obs)
        linear[k], angular[k], led[k] = command.linear, command.angular, command.led
        obs, _ = world.step(command)
        if k % (ticks // 10) == 0 and k:
            print(f"  world + robots: {k / ticks:.0%} of {ticks} ticks", flush=True)
    wall, both = time.perf_counter() - wall, time.process_time() - cpu
    replay, *_ = setup(method, arena, 1)
    cpu = time.process_time()
    for k in range(ticks):
        replay.step(Command(linear[k], angular[k], led[k]))
    alone = time.process_time() - cpu
    print(f"12 simulated hours ({ticks} ticks), {ROBOTS} robots, learning, in full: world + "
          f"robots {both:.0f} s CPU ({wall:.0f} s wall); world alone on the same commands "
          f"{alone:.0f} s CPU; ratio {both / alone:.2f} (target: at most 1.4)")  # fmt: skip


def robot_alone(method: str, arena: str, worlds: int, ticks: int) -> None:
    world, robots, obs, config, geometry, seeds = setup(method, arena, worlds)
    recorded = []
    for _ in range(ticks):
        recorded.append(obs)
        obs, _ = world.step(robots.act(obs))
    best = np.inf
    for _ in range(3):
        fresh = RobotBatch.for_worlds(config, geometry, seeds, ROBOTS, dt=robots.dt, core=CORE)
        start = time.process_time()
        for o in recorded:
            fresh.act(o)
        best = min(best, time.process_time() - start)
    rows = worlds * ROBOTS
    print(
        f"robot core alone, {method}, {worlds} world(s) x {ROBOTS} robots: "
        f"{best / ticks * 1e6:.0f} us/tick, {rows * ticks / best:,.0f} robot-steps/s (CPU time)"
    )


def world_and_robots(method: str, arena: str, worlds: int, ticks: int) -> float:
    world, robots, obs, *_ = setup(method, arena, worlds)
    wall, cpu, robot = run(world, robots, obs, ticks)
    rows = worlds * ROBOTS
    print(
        f"world + robots, {method}, {worlds} world(s) x {ROBOTS} robots, {ticks} ticks: "
        f"{rows * ticks / wall:,.0f} robot-steps/s wall, {rows * ticks / cpu:,.0f} CPU; "
        f"robots' share of the CPU time {robot / cpu:.0%}"
    )
    return cpu / ticks


def arithmetic(arena: str, worlds: int, ticks: int, repeats: int = 3) -> None:
    """Part 5 (module docstring): float against fixed, alternating, best of `repeats`."""
    modes = ("float", "fixed")
    both = {mode: np.inf for mode in modes}
    core = {mode: np.inf for mode in modes}
    for _ in range(repeats):
        for mode in modes:
            settings = {"ucb.arithmetic": mode}
            world, robots, obs, config, geometry, seeds = setup(
                "modular", arena, worlds, settings=settings
            )
            recorded = []
            cpu = time.process_time()
            for _ in range(ticks):
                recorded.append(obs)
                obs, _ = world.step(robots.act(obs))
            both[mode] = min(both[mode], time.process_time() - cpu)
            fresh = RobotBatch.for_worlds(config, geometry, seeds, ROBOTS, dt=robots.dt, core=CORE)
            cpu = time.process_time()
            for o in recorded:
                fresh.act(o)
            core[mode] = min(core[mode], time.process_time() - cpu)
    steps = worlds * ROBOTS * ticks
    print(f"modular float vs fixed, {worlds} world(s) x {ROBOTS} robots, {ticks} ticks, learning")
    print(f"(CPU time, best of {repeats} alternating runs):")
    for name, times in (("world + robots", both), ("robot core alone", core)):
        rates = {mode: steps / times[mode] for mode in modes}
        print(
            f"  {name:16s}: float {rates['float']:,.0f}, fixed {rates['fixed']:,.0f} "
            f"robot-steps/s; fixed / float = {rates['fixed'] / rates['float']:.3f}"
            " (target >= 0.90)"
        )


def _best(make, recorded: list, repeats: int, cores=("python", "compiled")) -> dict:
    """Best CPU s of `repeats` alternating replays of `recorded` per core, fresh robots each."""
    best = {core: np.inf for core in cores}
    for _ in range(repeats):
        for core in cores:
            robots = make(core=core)
            robots.act(recorded[0])  # the first call loads the compiled kernel
            cpu = time.process_time()
            for obs in recorded[1:]:
                robots.act(obs)
            best[core] = min(best[core], time.process_time() - cpu)
    return {core: seconds / (len(recorded) - 1) for core, seconds in best.items()}


def cores(method: str, arena: str, worlds: int, ticks: int, repeats: int = 3) -> None:
    """Part 6 (module docstring): the numpy path against the compiled path."""
    print(f"robot core, numpy path vs compiled path, {method}, learning (CPU time, best of "
          f"{repeats} alternating runs):")  # fmt: skip
    print("                         python us/tick  compiled us/tick  python / compiled")
    for count, length in ((1, ticks), (worlds, max(300, ticks // worlds))):
        world, robots, obs, config, geometry, seeds = setup(method, arena, count)
        recorded = []
        for _ in range(length):
            recorded.append(obs)
            obs, _ = world.step(robots.act(obs))
        best = _best(
            functools.partial(
                RobotBatch.for_worlds, config, geometry, seeds, ROBOTS, dt=robots.dt
            ),
            recorded,
            repeats,
        )
        label = f"{count} world(s) x {ROBOTS}"
        print(
            f"  {label:22s} {best['python'] * 1e6:15.1f}  {best['compiled'] * 1e6:16.1f}"
            f"  {best['python'] / best['compiled']:17.1f}"
        )
        if count == 1:  # a controller: robot 0 of this world, a batch of one
            alone = [select_rows(o, [0]) for o in recorded]
            best = _best(
                functools.partial(RobotBatch, config, geometry, seeds[:1], [0], dt=robots.dt),
                alone,
                repeats,
            )
            print(
                f"  {'one robot alone (act)':22s} {best['python'] * 1e6:15.1f}  "
                f"{best['compiled'] * 1e6:16.1f}  {best['python'] / best['compiled']:17.1f}"
                "   (target: compiled <= 10 us)"
            )


def main(args: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--method", default="modular")
    parser.add_argument("--arena", default="arena1")
    parser.add_argument("--worlds", type=int, default=20, help="worlds batched in part 2")
    parser.add_argument("--ticks", type=int, default=3000)
    parser.add_argument("--full-12h", action="store_true", help="run the 12 hours in full")
    parser.add_argument("--scaling-only", action="store_true", help="only part 4")
    parser.add_argument("--arithmetic-only", action="store_true", help="only part 5")
    parser.add_argument("--cores-only", action="store_true", help="only part 6")
    parser.add_argument("--twelve-hours-only", action="store_true",
                        help="only part 3, in full (as --full-12h)")  # fmt: skip
    parser.add_argument("--core", default="auto", choices=("auto", "compiled", "python"))
    parser.add_argument("--backend", choices=("pymunk", "argos"), default="pymunk",
                        help="argos: part 4, pymunk and ARGoS side by side")  # fmt: skip
    parser.add_argument("--substeps", type=int, help="the world's physics.substeps")
    parser.add_argument("--counts", help="part 4's robot counts, e.g. 4,16,36")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    opts = parser.parse_args(args)
    global CORE
    CORE = opts.core
    if opts.substeps is not None:
        WORLD["physics.substeps"] = opts.substeps
    counts = tuple(int(n) for n in opts.counts.split(",")) if opts.counts else (1, 4, 16, 36)
    if opts.child:  # one ARGoS case of side_by_side
        WORLD["backend"] = opts.backend
        scaling(opts.method, opts.arena, opts.ticks, counts, header=False)
        return 0
    print(describe())
    if opts.backend == "argos":
        return side_by_side(opts)
    print(f"robot core (parts 1-5): {opts.core}")
    if opts.cores_only:
        cores(opts.method, opts.arena, opts.worlds, opts.ticks)
        return 0
    if opts.arithmetic_only:
        arithmetic(opts.arena, opts.worlds, opts.ticks)
        return 0
    if opts.twelve_hours_only:
        twelve_hours(opts.method, opts.arena)
        return 0
    if opts.scaling_only:
        scaling(opts.method, opts.arena, opts.ticks)
        return 0
    robot_alone(opts.method, opts.arena, 1, opts.ticks)
    robot_alone(opts.method, opts.arena, opts.worlds, max(300, opts.ticks // opts.worlds))
    per_tick = world_and_robots(opts.method, opts.arena, 1, opts.ticks)
    world_and_robots(opts.method, opts.arena, opts.worlds, max(300, opts.ticks // opts.worlds))
    if opts.full_12h:
        twelve_hours(opts.method, opts.arena)
    else:
        print(
            f"12 simulated hours, {ROBOTS} robots, learning (projected from {opts.ticks} "
            f"ticks): {per_tick * TWELVE_HOURS:.0f} s CPU (target: under 180 s)"
        )
    scaling(opts.method, opts.arena, opts.ticks)
    arithmetic(opts.arena, opts.worlds, max(300, opts.ticks // opts.worlds))
    cores(opts.method, opts.arena, opts.worlds, opts.ticks)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
