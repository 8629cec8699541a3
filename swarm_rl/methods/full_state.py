"""What the learners over the 256 full boolean states share (paper Section 5.1)."""

from __future__ import annotations

import numpy as np

from swarm_contracts.types import SENSORS

from ..states import FULL_STATES
from .base import Layout, Method, StageInput


class FullStateMethod(Method):
    """Shared by the learners over the 256 full boolean states."""

    learns = True
    state_name = "full"
    epsilon = 0.0

    @classmethod
    def layouts(cls, variant: str | None = None) -> dict[str, Layout]:
        # the full extended state (9^8 states) is counted, never allocated
        return {
            state: Layout(count, cls._table_shapes(count), state == "binary")
            for state, count in (("binary", FULL_STATES), ("extended", 9**SENSORS))
        }

    @classmethod
    def _table_shapes(cls, states: int) -> dict:
        raise NotImplementedError

    def learner_arrays(self) -> dict[str, np.ndarray]:
        return self.learner.arrays()

    def _choose(self, stage: StageInput, learning: bool) -> tuple:
        eps = self.epsilon if learning else 0.0
        return self.learner.choose(stage.rows, stage.full_state, eps, stage.uniforms[:, :3])
