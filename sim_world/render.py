"""Draw a world: arena, bases, pucks, robots with their heading and sensor sectors.

    python -m sim_world.render --arena arena2 --robots 16 --seed 3 --out arena2.png

Each robot's 8 sectors are drawn out to the sensor's range (from the body
surface); a sector that senses something is filled up to the reading, red
for a robot and grey for a wall. ``--ticks`` first runs that many ticks of a
seeded random walk (carriers head for the nearest base), to show pucks
being carried. Uses matplotlib's Agg backend (no display needed).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from sim_world.backend import make_world
from sim_world.config import WorldConfig, load_world_config
from sim_world.placement import PlacementError
from swarm_contracts.configio import ConfigError
from swarm_contracts.types import KIND_ROBOT, Command, Observation

__all__ = ["draw", "main"]

_SECTOR_COLOURS = {KIND_ROBOT: "tab:red"}
_WALL_COLOUR = "0.55"


def _walk(world: Any, observation: Observation, ticks: int, seed: int) -> Observation:
    config = world.config
    rng = np.random.default_rng(seed)
    n = world.robots
    turn = np.zeros(n)
    centres = config.arena.base_centres()
    for _ in range(ticks):
        pose = observation.pose
        gap = pose[:, None, :2] - centres[None]
        home = centres[(gap**2).sum(axis=2).argmin(axis=1)]
        goal = np.arctan2(home[:, 1] - pose[:, 1], home[:, 0] - pose[:, 0])
        homing = np.angle(np.exp(1j * (goal - pose[:, 2]))) / config.dt
        turn = np.where(rng.random(n) < 0.1, rng.uniform(-2.0, 2.0, n), turn)
        angular = np.where(observation.carrying, homing, turn)
        led = np.where(observation.carrying, 2, 1).astype(np.uint8)
        observation, _ = world.step(Command(np.full(n, 0.2), angular, led))
    return observation


def draw(config: WorldConfig, observation: Observation, pucks: np.ndarray, out: Path) -> None:
    """Save a picture of `observation` (poses, readings) and `pucks` (P, 2) to `out`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Rectangle, Wedge

    side, radius, scale = config.arena.side, config.body_radius, config.body_scale
    reach, half = config.sensor.range_max * scale, config.sensor.half_width_deg
    fig, ax = plt.subplots(figsize=(7, 7), dpi=120)
    ax.add_patch(Rectangle((0, 0), side, side, fill=False, linewidth=3, edgecolor="black"))
    for base in config.arena.bases:
        ax.add_patch(Circle(base.centre, base.radius, color="tab:purple", alpha=0.35, lw=0))
        ax.add_patch(Circle(base.centre, base.radius, fill=False, ec="tab:purple", lw=2, zorder=2))
    for x, y in pucks:
        ax.add_patch(Circle((x, y), config.pucks.radius, color="black", alpha=0.8, lw=0))
    for row, (x, y, theta) in enumerate(observation.pose):
        for k in range(8):
            centre = math.degrees(theta) + 45.0 * k
            span = (centre - half, centre + half)
            ax.add_patch(Wedge((x, y), radius + reach, *span, width=reach, fc="none",
                               ec="tab:blue", lw=0.3, alpha=0.4))  # fmt: skip
            reading = observation.ranges[row, k] * scale  # reported / body_scale
            if np.isfinite(reading) and reading > 0:
                colour = _SECTOR_COLOURS.get(int(observation.kinds[row, k]), _WALL_COLOUR)
                ax.add_patch(Wedge((x, y), radius + reading, *span, width=reading,
                                   color=colour, alpha=0.3, lw=0))  # fmt: skip
        edge = "tab:orange" if observation.carrying[row] else "navy"
        ax.add_patch(Circle((x, y), radius, fc="tab:blue", ec=edge, lw=2, zorder=3))
        ax.plot([x, x + radius * math.cos(theta)], [y, y + radius * math.sin(theta)],
                color="white", lw=1.5, zorder=4)  # fmt: skip
    margin = 0.03
    ax.set_xlim(-margin, side + margin)
    ax.set_ylim(-margin, side + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    carrying = int(observation.carrying.sum())
    ax.set_title(
        f"{config.name}: {len(observation.pose)} robots, {len(pucks)} pucks, "
        f"tick {observation.tick} ({carrying} carrying, orange rim)\n"
        "sectors: outline = sensor range; red = robot sensed, grey = wall sensed",
        fontsize=9,
    )
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``python -m sim_world.render``; exits 2 on bad input."""
    parser = argparse.ArgumentParser(description="Draw a foraging world to a PNG file.")
    parser.add_argument("--arena", default="arena1", help="arena name in world.yaml")
    parser.add_argument("--robots", type=int, default=16, help="number of robots")
    parser.add_argument("--seed", type=int, default=0, help="root seed")
    parser.add_argument("--ticks", type=int, default=0, help="random-walk ticks before drawing")
    parser.add_argument("--config", type=Path, help="world.yaml (default: the packaged one)")
    parser.add_argument("--out", type=Path, required=True, help="PNG file to write")
    args = parser.parse_args(argv)
    if args.robots < 1 or args.ticks < 0 or args.seed < 0:
        parser.error("--robots must be >= 1, --ticks and --seed >= 0")
    try:
        config = load_world_config(args.config, args.arena)
        world = make_world(config, args.robots)
        observation, _ = world.reset(seed=args.seed)
        observation = _walk(world, observation, args.ticks, args.seed)
    except (ConfigError, PlacementError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    draw(config, observation, world.pucks, args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
