"""Per-robot random draws, batched, each row depending only on its own robot's stream.

Robot i of a world with root seed s draws from ``robot_stream(s, i)``
(`swarm_contracts.seeding`). Its draws come in blocks: block j is a fixed-size
array of uniforms from the generator seeded by the stream's j-th child
(``SeedSequence(s, spawn_key=(1, i, j))``), and every control tick consumes
exactly one row of ``PER_TICK`` uniforms, used or not. A robot's draws
therefore depend only on its seed, its id and the tick count: it behaves
the same alone (its ROS process) and in a batch of any size, and the whole
random state is the tick count, which makes saving and resuming exact.
"""

from __future__ import annotations

import numpy as np

from swarm_contracts.seeding import robot_stream

PER_TICK = 6
"""Uniforms per robot per tick: 0-1 foraging (wander, wall turns), 2-5 the method."""
BLOCK_TICKS = 256
"""Ticks per block of draws."""


class RobotStreams:
    """Uniform draws for B robots: `next()` gives one tick's (B, PER_TICK) array."""

    def __init__(self, seeds: np.ndarray, robot_ids: np.ndarray) -> None:
        self.seeds = np.asarray(seeds, dtype=np.int64)
        self.robot_ids = np.asarray(robot_ids, dtype=np.int64)
        if self.seeds.shape != self.robot_ids.shape or self.seeds.ndim != 1:
            raise ValueError(
                f"seeds {self.seeds.shape} and robot_ids {self.robot_ids.shape} must be"
                " equal-length 1-D arrays"
            )
        if (self.seeds < 0).any() or (self.robot_ids < 0).any():
            raise ValueError("seeds and robot ids must be non-negative")
        self._keys = [
            robot_stream(int(s), int(i)) for s, i in zip(self.seeds, self.robot_ids, strict=True)
        ]
        # tick-major, so that one tick's draws of all robots are contiguous
        # (robot-major, a tick's rows lay BLOCK_TICKS * PER_TICK doubles apart)
        self._block = np.empty((BLOCK_TICKS, len(self.seeds), PER_TICK))
        self.ticks = 0
        """Ticks consumed so far (the whole random state)."""
        self._loaded = -1
        self._compiled: tuple | None = None

    def use_compiled(self) -> None:
        """Fill the blocks with `swarm_rl.draws.fill` (numba), the same draws ~4x faster."""
        from . import draws

        words = draws.entropy_words(self._keys)
        if words is not None:
            self._compiled = (draws.fill, *words)

    def _fill(self, block: int) -> None:
        if self._compiled is not None and block < 2**32:
            fill, entropy, lengths = self._compiled
            fill(entropy, lengths, block, self._block)
            self._loaded = block
            return
        for row, key in enumerate(self._keys):
            child = np.random.SeedSequence(key.entropy, spawn_key=(*key.spawn_key, block))
            self._block[:, row] = np.random.default_rng(child).random((BLOCK_TICKS, PER_TICK))
        self._loaded = block

    def next(self) -> np.ndarray:
        """This tick's uniforms (B, PER_TICK) in [0, 1); a view valid until the next call."""
        block, row = divmod(self.ticks, BLOCK_TICKS)
        if block != self._loaded:
            self._fill(block)
        self.ticks += 1
        return self._block[row]

    def seek(self, ticks: int) -> None:
        """Continue as if `ticks` ticks had been consumed (resuming a saved run)."""
        if ticks < 0:
            raise ValueError(f"ticks must be non-negative, got {ticks}")
        self.ticks = int(ticks)
