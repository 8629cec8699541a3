"""The council's bound: the modular method with a perfect learner behind every blocked sensor.

Issue 11 asks, for a claim that disagrees, for its measured cause. Claim 3
(modular about equal to dynamic window) depends first on how much a blocked
learner's vote can move the fused action at all. This probe replaces the vote
of every blocked sensor's learner by dynamic window's own choice (what a learner
that had learned dynamic window's policy would vote), keeps the clear learners'
fixed votes and the council as they are, and measures the pucks delivered, next
to random, dynamic window and the modular method with fresh (untrained) and
learning tables, under both readings of the clear learner's vote.

Same worlds and seeds for every arm; a warm-up, then an evaluation window.

    .venv/bin/python bench/oracle_council.py [--robots 8 28] [--seeds 3] [--minutes 10]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from machine_info import describe

from sim_world import WorldBatch, load_world_config
from swarm_contracts.configio import with_overrides
from swarm_rl import actions, council
from swarm_rl.config import RobotConfig
from swarm_rl.methods import Choice, ModularMethod, StageInput
from swarm_rl.robot import ArenaGeometry, RobotBatch


def oracle_decide(method: ModularMethod, stage: StageInput, learning: bool) -> Choice:
    """Every blocked learner votes dynamic window's action; the clear ones as configured."""
    votes = np.repeat(method.clear_votes, len(stage.rows), axis=0)
    best = actions.dynamic_window(stage.ranges, method.config.avoidance.dynamic_window_clearance)
    votes = np.where(stage.block, best[:, None], votes)
    dist = council.distribution(votes, method.kernel)
    action = council.sample(dist, stage.uniforms[:, 3])
    heading = actions.vectorial_heading(action)
    return Choice(action, heading, dist, np.ones(len(action), dtype=bool), votes)


def arm(arena: str, robots: int, seeds: list[int], method: str, robot: dict, ticks: tuple):
    """Pucks per world (W,) in the evaluation window of one arm."""
    world_config = load_world_config(arena=arena)
    name = "modular" if method.startswith("modular") else method
    config = with_overrides(RobotConfig(), {"method.name": name, **robot}, "oracle probe")
    world = WorldBatch(world_config, robots, len(seeds))
    obs, _ = world.reset(seeds=seeds)
    batch = RobotBatch.for_worlds(
        config, ArenaGeometry.from_arena(world_config.arena), seeds, robots,
        dt=world_config.dt, learning=method == "modular_learning",
    )  # fmt: skip
    if method == "modular_oracle":
        batch.method.uses_surroundings = True  # it needs the ranges
        batch.method.decide = lambda stage, learning: oracle_decide(batch.method, stage, learning)
    warm, evaluation = ticks
    pucks = np.zeros(len(seeds), dtype=np.int64)
    for tick in range(warm + evaluation):
        if tick == warm:
            batch.learning = False
        obs, events = world.step(batch.act(obs))
        if tick >= warm and events.records:
            pucks += events.delivered.reshape(len(seeds), robots).sum(axis=1)
    return pucks


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--arena", default="arena1")
    parser.add_argument("--robots", type=int, nargs="+", default=[8, 28])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--warmup-minutes", type=float, default=15.0)
    parser.add_argument("--minutes", type=float, default=10.0)
    args = parser.parse_args(argv)
    print(describe(), flush=True)
    seeds = list(range(args.seeds))
    ticks = (round(args.warmup_minutes * 600), round(args.minutes * 600))
    print(
        f"{args.arena}, seeds {seeds}, {args.warmup_minutes:g} min warm-up (learning on for "
        f"'modular learning'), then pucks in {args.minutes:g} min with learning off"
    )
    arms = ("random", "dynamic_window", "modular_fresh", "modular_learning", "modular_oracle")
    for robots in args.robots:
        for vote in ("sector", "heading"):
            cells = []
            for method in arms:
                if method in ("random", "dynamic_window") and vote == "heading":
                    continue
                started = time.perf_counter()
                pucks = arm(args.arena, robots, seeds, method, {"council.clear_vote": vote}, ticks)
                cells.append(
                    f"{method} {pucks.mean():.1f} ({time.perf_counter() - started:.0f} s)"
                )
            print(f"{robots:3d} robots, clear vote {vote:7s}: " + "; ".join(cells), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
