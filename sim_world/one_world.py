"""One world as a batch of one: what every backend's single world shares.

`sim_world.World` (pymunk) and `sim_world.argos.ArgosWorld` are each a batch
of one world of their backend; this base class gives them the contract's
single-world face over that batch (`_batch`, set by the subclass): the
read-only state, `reset(seed=...)`, `step` and `observe`. It imports no engine.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from sim_world.config import WorldConfig
from swarm_contracts.types import Command, Events, Observation


class OneWorld:
    """One foraging world of `robots` robots over `_batch`, a batch of one world."""

    _batch: Any
    config: WorldConfig
    robots: int

    @property
    def tick(self) -> int:
        """Ticks since reset (-1 before the first reset)."""
        return self._batch.tick

    @property
    def pose(self) -> np.ndarray:
        """(robots, 3) x, y (m), theta (rad, in (-pi, pi]) (a copy)."""
        return self._batch.pose

    @property
    def carrying(self) -> np.ndarray:
        """(robots,) bool: the robot carries a puck (a copy)."""
        return self._batch.carrying

    @property
    def pucks(self) -> np.ndarray:
        """(pucks.count, 2) centres of the pucks on the floor, m (a copy)."""
        return self._batch.pucks[0]

    @property
    def delivered(self) -> np.ndarray:
        """(bases,) pucks delivered to each base since reset."""
        return self._batch.delivered[0]

    @property
    def led(self) -> np.ndarray:
        """(robots,) uint8 LED states from the last command."""
        return self._batch.led

    def reset(
        self, *, seed: int, options: Mapping[str, Any] | None = None
    ) -> tuple[Observation, dict[str, Any]]:
        """Start afresh from root seed `seed`; returns the tick-0 observation and info.

        `options` as in the batch's `reset`, with ``"pucks"`` shaped (pucks.count, 2).
        """
        options = dict(options or {})
        if options.get("pucks") is not None:
            options["pucks"] = np.asarray(options["pucks"], dtype=float)[None]
        observation, info = self._batch.reset(seeds=[seed], options=options)
        return observation, {"seed": info["seeds"][0]}

    def step(self, commands: Command) -> tuple[Observation, Events]:
        """Advance one tick (the batch's tick order); arrays are (robots, ...)."""
        return self._batch.step(commands)

    def observe(self) -> Observation:
        """The observation of the current state."""
        return self._batch.observe()
