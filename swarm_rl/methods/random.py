"""The random baseline (paper Section 5.1): a uniformly random heading of the 8."""

from __future__ import annotations

import numpy as np

from .. import actions, encodings
from ..learners.common import offsets_from_uniform
from .base import Choice, Method, StageInput


class RandomMethod(Method):
    """A uniformly random heading of the 8."""

    name = "random"
    label = "Random"
    tick_kernel = encodings.TICK_RANDOM

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        m = len(stage.rows)
        action = offsets_from_uniform(stage.uniforms[:, 1], self.actions)
        dist = np.full((m, self.actions), 1.0 / self.actions)
        heading = actions.vectorial_heading(action)
        return Choice(action, heading, dist, np.zeros(m, dtype=bool))
