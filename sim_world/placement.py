"""Seeded random placement of robots (start poses) and pucks (free spots).

Both use rejection sampling on the world's generator, drawing candidates in
fixed-size chunks so that a seed always gives the same placements. A
request that cannot be met within the configured number of draws is an
error, never an endless loop.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sim_world.capacity import PlacementError, check_fits
from sim_world.config import WorldConfig
from sim_world.kernels import first_free

__all__ = [
    "PlacementError",
    "check_fits",
    "free_puck_spot",
    "free_spot_among",
    "lattice_positions",
    "lattice_sites",
    "reset_option",
    "start_poses",
]

_CHUNK = 64  # candidates drawn at a time


def start_poses(config: WorldConfig, robots: int, rng: np.random.Generator) -> np.ndarray:
    """(robots, 3) start poses x, y (m), theta (rad): uniform, not overlapping.

    Bodies keep ``start_clearance`` from each other and from the walls.
    Random placement gives up on a robot after ``pucks.spawn_attempts`` draws
    (a crowd denser than random sequential placement can reach, e.g. a
    scaled-up body); the robots then start on random sites of a jittered
    hexagonal lattice instead (`lattice_positions`). Raises `PlacementError`
    when the robots cannot fit (a packing bound, or the lattice is too small).
    """
    check_fits(config, robots)
    side, radius, gap = config.arena.side, config.body_radius, config.start_clearance
    low, high = radius + gap, side - radius - gap
    spacing = 2.0 * radius + gap
    placed = np.empty((robots, 2))
    attempts = config.pucks.spawn_attempts
    for i in range(robots):
        tried = 0
        while tried < attempts:
            cand = rng.uniform(low, high, size=(_CHUNK, 2))
            tried += _CHUNK
            d2 = ((cand[:, None, :] - placed[None, :i, :]) ** 2).sum(axis=2)
            ok = np.flatnonzero((d2 >= spacing * spacing).all(axis=1))
            if ok.size:
                placed[i] = cand[ok[0]]
                break
        else:
            placed = lattice_positions(config, robots, rng)
            break
    theta = rng.uniform(-math.pi, math.pi, size=robots)
    return np.column_stack((placed, theta))


def lattice_sites(config: WorldConfig) -> np.ndarray:
    """(S, 2) centres of the hexagonal lattice of spacing 2 r + clearance that fits
    the arena with the clearance to the walls (the rows of the longer fit)."""
    side, radius, gap = config.arena.side, config.body_radius, config.start_clearance
    low, high = radius + gap, side - radius - gap
    spacing = 2.0 * radius + gap
    if high < low:
        return np.empty((0, 2))
    rows = int((high - low) / (spacing * math.sqrt(3.0) / 2.0) + 1e-9) + 1
    sites = []
    for r in range(rows):
        y = low + r * spacing * math.sqrt(3.0) / 2.0
        x0 = low + (spacing / 2.0 if r % 2 else 0.0)
        count = int((high - x0) / spacing + 1e-9) + 1
        sites.extend((x0 + c * spacing, y) for c in range(count))
    return np.array(sites, dtype=float).reshape(-1, 2)


def lattice_positions(config: WorldConfig, robots: int, rng: np.random.Generator) -> np.ndarray:
    """(robots, 2) centres: `robots` random sites of `lattice_sites`, the whole
    lattice shifted by a random offset within its slack to the walls."""
    sites = lattice_sites(config)
    if robots > len(sites):
        raise PlacementError(
            f"{robots} robots do not fit arena {config.name} even on a hexagonal lattice "
            f"(at most {len(sites)} with body radius {config.body_radius} m)"
        )
    side, radius, gap = config.arena.side, config.body_radius, config.start_clearance
    slack = (side - radius - gap) - sites.max(axis=0)  # room to the upper walls
    chosen = np.sort(rng.choice(len(sites), size=robots, replace=False))
    return sites[chosen] + rng.uniform(0.0, 1.0, size=2) * np.maximum(slack, 0.0)


def free_puck_spot(
    config: WorldConfig,
    rng: np.random.Generator,
    pucks: np.ndarray,
    robots: np.ndarray,
) -> np.ndarray:
    """A uniformly random free spot (x, y), m, for a new puck.

    Free: the puck lies inside the walls and overlaps no base, none of the
    other `pucks` (shape (P, 2)) and no robot body (centres `robots`, (N, 2)).
    Raises `PlacementError` after ``pucks.spawn_attempts`` failed draws.
    """
    pucks = np.asarray(pucks, dtype=float).reshape(-1, 2)
    robots = np.asarray(robots, dtype=float).reshape(-1, 2)
    return free_spot_among(config, rng, pucks[:0], pucks, robots)


def free_spot_among(
    config: WorldConfig,
    rng: np.random.Generator,
    pucks_before: np.ndarray,
    pucks_after: np.ndarray,
    robots: np.ndarray,
) -> np.ndarray:
    """`free_puck_spot` with the other pucks given in two parts, (P1, 2) and (P2, 2).

    The same draws and the same spot as `free_puck_spot`: each candidate is
    tested against every base, puck and robot with the same squared
    distances and bounds, all obstacles in one (candidates, obstacles) array.
    """
    side, rp = config.arena.side, config.pucks.radius
    centres, radii = config.arena.base_centres(), config.arena.base_radii()
    pucks = len(pucks_before) + len(pucks_after)
    obstacles = np.concatenate((centres, pucks_before, pucks_after, robots))
    bounds = np.empty(len(obstacles))
    bounds[: len(centres)] = (radii + rp) ** 2
    bounds[len(centres) : len(centres) + pucks] = (2.0 * rp) ** 2
    bounds[len(centres) + pucks :] = (rp + config.body_radius) ** 2
    ox, oy = obstacles[:, 0].copy(), obstacles[:, 1].copy()
    tried = 0
    while tried < config.pucks.spawn_attempts:
        cand = rng.uniform(rp, side - rp, size=(_CHUNK, 2))
        tried += _CHUNK
        # dx^2 + dy^2 per (candidate, obstacle), as ((c - o)^2).sum(axis=-1) adds them
        hit = first_free(cand, ox, oy, bounds)
        if hit >= 0:
            return cand[hit]
    raise PlacementError(
        f"no free spot for a puck in arena {config.name} after "
        f"{config.pucks.spawn_attempts} random draws; use fewer pucks or robots"
    )


def reset_option(
    config: WorldConfig, value: Any, shape: tuple[int, ...], name: str
) -> np.ndarray | None:
    """A scripted reset's ``poses`` or ``pucks`` (`name`) as a float array of `shape`,
    checked (finite, every body inside the arena); None when not given."""
    if value is None:
        return None
    array = np.array(value, dtype=float)
    if array.shape != shape:
        raise ValueError(f"reset option {name} must have shape {shape}, got {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError(f"reset option {name} has non-finite values")
    side = config.arena.side
    margin = config.body_radius if name == "poses" else config.pucks.radius
    xy = array[..., :2]
    if (xy < margin).any() or (xy > side - margin).any():
        raise ValueError(f"reset option {name}: a body would stick out of the arena")
    return array
