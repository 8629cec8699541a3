"""Sweep throughput: robot-steps per second per core with learners, and the full protocol's cost.

Runs the experiment layer's real work item (`swarm_harness.experiments.protocol.run_task`:
a WorldBatch of W worlds driven by one RobotBatch, learning on) in this process,
one core, for each learning method at 36 robots, and for the modular method at
other robot counts (the per-tick overhead makes small swarms slower per
robot-step). Then it estimates the wall time of config/experiments/paper.yaml on
this machine: the sum over its runs of robot-steps / rate(method, robots), divided
by the cores.

    .venv/bin/python bench/bench_sweep.py [--minutes 2] [--worlds 4] [--cores 2]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np
from machine_info import describe

from swarm_harness.experiments.protocol import run_task
from swarm_harness.experiments.schema import load_experiment
from swarm_harness.experiments.sweep import RunSpec, Task, expand
from swarm_rl import registry

ROOT = Path(__file__).resolve().parent.parent
TARGET = 300_000


def measure(method: str, robots: int, worlds: int, minutes: float) -> float:
    """Robot-steps per second of one work item of `worlds` worlds, learning on."""
    actions = registry.get(method).action_space
    runs = tuple(
        RunSpec(
            arena="arena1",
            robots=robots,
            method=method,
            reward="delta",
            actions=actions,
            seed=seed,
            learning_hours=minutes / 60.0,
            evaluation_minutes=0.1,
            curve_window_minutes=minutes,
        )
        for seed in range(worlds)
    )
    task = Task(runs)
    start = time.perf_counter()
    run_task(task)
    return task.robot_steps / (time.perf_counter() - start)


def rate_for(run: RunSpec, at36: dict[str, float], by_robots: dict[int, float]) -> float:
    """Estimated rate of `run`: modular's curve over robot counts, scaled by its method."""
    counts = sorted(by_robots)
    modular = float(np.interp(run.robots, counts, [by_robots[n] for n in counts]))
    method = run.method if run.method in at36 else "modular"
    return modular * at36[method] / at36["modular"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--minutes", type=float, default=2.0, help="simulated minutes per item")
    parser.add_argument("--worlds", type=int, default=4, help="worlds per work item (batch)")
    parser.add_argument("--cores", type=int, default=os.cpu_count() or 1, help="for estimates")
    parser.add_argument("--counts", default="4,12,20,28,36", help="robot counts for modular")
    args = parser.parse_args()
    print(describe())
    print(f"work item: {args.worlds} worlds, {args.minutes:g} simulated min of learning, 1 core")
    # warm-up: the first run in a process loads (or compiles) the world's numba
    # kernels; a sweep's worker pays that once, not once per work item
    start = time.perf_counter()
    measure("modular", 4, 1, 0.1)
    print(f"warm-up (kernels loaded or compiled): {time.perf_counter() - start:.1f} s")
    at36 = {}
    for method in registry.learning_names():
        at36[method] = measure(method, 36, args.worlds, args.minutes)
        print(f"  36 robots  {method:24s} {at36[method]:>10,.0f} robot-steps/s per core")
    by_robots = {36: at36["modular"]}
    for robots in (int(n) for n in args.counts.split(",")):
        if robots != 36:
            by_robots[robots] = measure("modular", robots, args.worlds, args.minutes)
            print(f"  {robots:2d} robots  modular {by_robots[robots]:>27,.0f} robot-steps/s")
    mean36 = sum(at36.values()) / len(at36)
    verdict = "meets" if mean36 >= TARGET else "BELOW"
    print(f"mean over learners at 36 robots: {mean36:,.0f} robot-steps/s per core "
          f"({verdict} the target of {TARGET:,})")  # fmt: skip
    paper = load_experiment(ROOT / "config" / "experiments" / "paper.yaml")
    runs = expand(paper)
    steps = sum(run.robot_steps for run in runs)
    seconds = sum(run.robot_steps / rate_for(run, at36, by_robots) for run in runs)
    hours = seconds / args.cores / 3600.0
    print(f"full protocol (paper.yaml): {len(runs):,} runs, {steps / 1e9:.1f} billion "
          f"robot-steps; estimated {hours:,.0f} h on {args.cores} cores "
          f"({hours / 24:.1f} days) at these rates")  # fmt: skip
    at_target = steps / (TARGET * args.cores) / 3600.0
    print(f"  (at the target {TARGET:,} robot-steps/s per core it would be {at_target:,.1f} h)")


if __name__ == "__main__":
    main()
