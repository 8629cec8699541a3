"""The dynamic-window baseline (paper Section 5.1): the free sector nearest the heading."""

from __future__ import annotations

import numpy as np

from .. import actions, encodings
from .base import Choice, Method, StageInput


class DynamicWindowMethod(Method):
    """The free sector closest to the current heading (no learning)."""

    name = "dynamic_window"
    label = "Dynamic window"
    uses_surroundings = True
    tick_kernel = encodings.TICK_DYNAMIC_WINDOW

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        m = len(stage.rows)
        action = actions.dynamic_window(
            stage.ranges, self.config.avoidance.dynamic_window_clearance
        )
        dist = np.zeros((m, self.actions))
        dist[np.arange(m), action] = 1.0
        return Choice(action, actions.vectorial_heading(action), dist, np.ones(m, dtype=bool))
