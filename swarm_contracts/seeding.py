"""Seed streams: one root seed, split with `numpy.random.SeedSequence`.

The world and each robot draw from their own stream, derived from the root
seed and their role alone (not from the number of robots), so that robot 3's
controller gets the same stream in-process, in its own ROS process, and in a
swarm of any size. No library code touches numpy's global RNG.
"""

from __future__ import annotations

import numpy as np

WORLD_KEY = 0
ROBOT_KEY = 1


def world_stream(seed: int) -> np.random.SeedSequence:
    """The world's seed sequence for root `seed`."""
    return np.random.SeedSequence(entropy=seed, spawn_key=(WORLD_KEY,))


def robot_stream(seed: int, robot: int) -> np.random.SeedSequence:
    """Robot `robot`'s seed sequence for root `seed` (independent of swarm size)."""
    return np.random.SeedSequence(entropy=seed, spawn_key=(ROBOT_KEY, robot))


def world_rng(seed: int) -> np.random.Generator:
    """A generator on the world's stream."""
    return np.random.default_rng(world_stream(seed))
