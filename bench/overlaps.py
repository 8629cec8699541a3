"""Worst body overlaps of the world's physics, for the figures in docs/model.md ("World").

Two scenarios, no collision avoidance (the physics' worst case): ``walk``, a
random walk at top speed (bench_world's controller), and ``jam``, every robot
driving at top speed towards the lower-left corner (arena2's base). Prints the
deepest robot-robot overlap and the deepest press into a wall over the run, in
mm of the physical body. ``--set key=value`` overrides world settings (e.g.
``--set physics.push=true``); ``--no-wall-hold-back`` lets robots drive into
walls too (for the push reading's comparison only).

    python bench/overlaps.py [--arena arena1] [--robots 36] [--ticks 2000] [--scenario walk]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # this checkout first

from machine_info import describe

from sim_world import Command, WorldBatch, load_world_config
from sim_world.kernels import hold_back
from swarm_contracts.configio import with_overrides


class _NoWallHoldBack(WorldBatch):
    def _hold_back(self, velocity: np.ndarray) -> np.ndarray:
        contacts = self._sensed.contacts
        normals = contacts.normals.view(float).reshape(-1, 2)
        out = np.empty_like(velocity)
        hold_back(velocity, contacts.rows, normals, np.zeros_like(self._sensed.walls), out)
        return out


def worst_overlaps(config, robots: int, ticks: int, scenario: str, seed: int, walls: bool):
    """(robot-robot, robot-wall) deepest overlaps over the run, m."""
    batch = (WorldBatch if walls else _NoWallHoldBack)(config, robots, 1)
    observation, _ = batch.reset(seeds=[seed])
    rng = np.random.default_rng(seed)
    speed = np.full(robots, config.robot.max_linear)
    led = np.ones(robots, dtype=np.uint8)
    turn = np.zeros(robots)
    side, radius = config.arena.side, config.body_radius
    worst_pair = worst_wall = 0.0
    for _ in range(ticks):
        pose = observation.pose
        if scenario == "jam":
            goal = np.arctan2(-pose[:, 1], -pose[:, 0])
            turn = np.angle(np.exp(1j * (goal - pose[:, 2]))) / config.dt
        else:
            turn = np.where(rng.random(robots) < 0.1, rng.uniform(-2.0, 2.0, robots), turn)
        observation, _ = batch.step(Command(speed, turn, led))
        xy = observation.pose[:, :2]
        worst_wall = max(worst_wall, float((radius - np.minimum(xy, side - xy)).max()))
        gaps = np.linalg.norm(xy[:, None] - xy[None], axis=2) + np.eye(robots) * 9.0
        worst_pair = max(worst_pair, float(2 * radius - gaps.min()))
    return worst_pair, worst_wall


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--arena", default="arena1")
    parser.add_argument("--robots", type=int, default=36)
    parser.add_argument("--ticks", type=int, default=2000)
    parser.add_argument("--scenario", choices=("walk", "jam"), default="walk")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--no-wall-hold-back", action="store_true")
    args = parser.parse_args(argv)
    overrides = {}
    for item in args.set:
        key, _, value = item.partition("=")
        overrides[key] = yaml.safe_load(value)
    config = load_world_config(arena=args.arena)
    if overrides:
        config = with_overrides(config, overrides, "--set")
    pair, wall = worst_overlaps(
        config, args.robots, args.ticks, args.scenario, args.seed, not args.no_wall_hold_back
    )
    print(describe())
    print(f"worst overlap: robots {1000 * pair:.1f} mm, wall {1000 * wall:.1f} mm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
