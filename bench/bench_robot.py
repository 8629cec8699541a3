"""Benchmark of the robot core (swarm_rl), alone and driving the world.

Prints, with the command line and the machine:

1. robot core alone: `RobotBatch.act` replaying recorded observations of a
   world of 36 robots (1 world, and --worlds worlds batched), robot-steps/s;
2. world + robots in one process (WorldBatch + RobotBatch, modular,
   learning), robot-steps/s, and the robots' share of the time;
3. 12 simulated hours of learning with 36 robots (one world): measured over
   --ticks ticks and projected, or run in full with --full-12h.

Usage: python bench/bench_robot.py [--method modular] [--worlds 20] [--ticks 3000]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


from machine_info import describe

from sim_world import WorldBatch, load_world_config
from sim_world.configio import with_overrides
from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch

ROBOTS = 36
TWELVE_HOURS = 12 * 3600 * 10  # ticks at 10 Hz


def setup(method: str, arena: str, worlds: int, learning: bool = True):
    world_config = load_world_config(arena=arena)
    geometry = ArenaGeometry.from_arena(world_config.arena)
    config = with_overrides(RobotConfig(), {"method.name": method})
    world = WorldBatch(world_config, ROBOTS, worlds)
    seeds = list(range(worlds))
    obs, _ = world.reset(seeds=seeds)
    robots = RobotBatch.for_worlds(config, geometry, seeds, ROBOTS, learning=learning)
    return world, robots, obs, config, geometry, seeds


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


def robot_alone(method: str, arena: str, worlds: int, ticks: int) -> None:
    world, robots, obs, config, geometry, seeds = setup(method, arena, worlds)
    recorded = []
    for _ in range(ticks):
        recorded.append(obs)
        obs, _ = world.step(robots.act(obs))
    best = np.inf
    for _ in range(3):
        fresh = RobotBatch.for_worlds(config, geometry, seeds, ROBOTS)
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


def main(args: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--method", default="modular")
    parser.add_argument("--arena", default="arena1")
    parser.add_argument("--worlds", type=int, default=20, help="worlds batched in part 2")
    parser.add_argument("--ticks", type=int, default=3000)
    parser.add_argument("--full-12h", action="store_true", help="run the 12 hours in full")
    opts = parser.parse_args(args)
    print(describe())
    robot_alone(opts.method, opts.arena, 1, opts.ticks)
    robot_alone(opts.method, opts.arena, opts.worlds, max(300, opts.ticks // opts.worlds))
    per_tick = world_and_robots(opts.method, opts.arena, 1, opts.ticks)
    world_and_robots(opts.method, opts.arena, opts.worlds, max(300, opts.ticks // opts.worlds))
    if opts.full_12h:
        world, robots, obs, *_ = setup(opts.method, opts.arena, 1)
        wall, cpu, _ = run(world, robots, obs, TWELVE_HOURS)
        print(f"12 simulated hours, {ROBOTS} robots, learning: {wall:.0f} s wall, {cpu:.0f} s CPU")
    else:
        print(
            f"12 simulated hours, {ROBOTS} robots, learning (projected from {opts.ticks} "
            f"ticks): {per_tick * TWELVE_HOURS:.0f} s CPU (target: under 180 s)"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
