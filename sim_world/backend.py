"""The one place that builds a world: the backend is the configuration's ``backend``.

``pymunk`` gives `sim_world.World` / `sim_world.WorldBatch`; ``argos`` gives
`sim_world.argos.ArgosWorld` / `ArgosWorldBatch` (ARGoS3 with the Krembot
plugin, the same contract). Both are imported only when chosen: neither
numba nor ARGoS loads for a backend not in use.
"""

from __future__ import annotations

from typing import Any

from sim_world.config import WorldConfig

__all__ = ["make_world", "make_world_batch"]


def make_world(config: WorldConfig, robots: int) -> Any:
    """One world of `robots` robots on ``config.backend``."""
    if config.backend == "argos":
        from sim_world.argos.world import ArgosWorld

        return ArgosWorld(config, robots)
    from sim_world.world import World

    return World(config, robots)


def make_world_batch(config: WorldConfig, robots: int, worlds: int) -> Any:
    """`worlds` independent worlds of `robots` robots on ``config.backend``."""
    if config.backend == "argos":
        from sim_world.argos.world import ArgosWorldBatch

        return ArgosWorldBatch(config, robots, worlds)
    from sim_world.world import WorldBatch

    return WorldBatch(config, robots, worlds)
