"""Where a forager's time goes, per arena: carrying a puck home vs searching for the next.

For claim 5 (arena 3 easier than arena 1): from the world's own pickup and
delivery events, per delivered puck, the carry time (pickup to delivery) and
the search time (a delivery to the same robot's next pickup), and how often
the wall rule turns a carrier back. No learning: the random method, so that
the arenas differ only by their bases.

    .venv/bin/python bench/forage_times.py [--robots 4 12] [--seeds 3] [--minutes 20]
"""

from __future__ import annotations

import argparse

import numpy as np
from machine_info import describe

from sim_world import WorldBatch, load_world_config
from swarm_contracts.configio import with_overrides
from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch


def times(arena: str, robots: int, seeds: list[int], ticks: int) -> tuple[float, ...]:
    """(deliveries per world, mean carry s, mean search s, wall turns per delivery)."""
    config = load_world_config(arena=arena)
    world = WorldBatch(config, robots, len(seeds))
    obs, _ = world.reset(seeds=seeds)
    robot_config = with_overrides(RobotConfig(), {"method.name": "random"}, "forage_times")
    geometry = ArenaGeometry.from_arena(config.arena)
    batch = RobotBatch.for_worlds(
        robot_config, geometry, seeds, robots, dt=config.dt, learning=False
    )
    picked: dict[int, int] = {}
    dropped: dict[int, int] = {}
    carry, search, walls = [], [], 0
    for _ in range(ticks):
        hold = batch.foraging.hold_end.copy()  # a wall turn starts a hold; an avoidance action too
        command = batch.act(obs)
        turned = (batch.foraging.hold_end > hold) & ~batch.foraging.avoiding
        walls += int((turned & np.asarray(obs.carrying)).sum())
        obs, events = world.step(command)
        for event in events.records:
            if event.kind == "pickup":
                picked[event.robot] = event.tick
                if event.robot in dropped:
                    search.append(event.tick - dropped[event.robot])
            else:
                carry.append(event.tick - picked.pop(event.robot))
                dropped[event.robot] = event.tick
    dt = config.dt
    n = len(carry)
    return n / len(seeds), np.mean(carry) * dt, np.mean(search) * dt, walls / max(n, 1)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--robots", type=int, nargs="+", default=[4, 12])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--minutes", type=float, default=20.0)
    args = parser.parse_args(argv)
    print(describe(), flush=True)
    seeds = list(range(args.seeds))
    for arena in ("arena1", "arena3"):
        for robots in args.robots:
            d, c, s, w = times(arena, robots, seeds, round(args.minutes * 600))
            print(
                f"{arena} {robots:2d} robots, random, {args.minutes:g} min, seeds {seeds}: "
                f"{d:.0f} pucks per world; per puck: carry {c:.1f} s, search {s:.1f} s; "
                f"wall turns while carrying {w:.2f}",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
