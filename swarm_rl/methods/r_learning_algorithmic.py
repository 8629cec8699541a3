"""R-learning over the 256 full states choosing among the algorithms (paper Section 5.4)."""

from __future__ import annotations

from .. import actions
from ..states import FULL_STATES
from .base import Choice, Layout, StageInput
from .r_learning import RLearningMethod


class RLearningAlgorithmicMethod(RLearningMethod):
    """R-learning over 256 states choosing among Repel, Dynamic Window and Aggression."""

    name = "r_learning_algorithmic"
    label = "R-learning (algorithmic)"
    action_space = "algorithmic"
    uses_surroundings = True
    actions = len(actions.ALGORITHMS)

    @classmethod
    def layouts(cls, variant: str | None = None) -> dict[str, Layout]:
        return {"binary": Layout(FULL_STATES, cls._table_shapes(FULL_STATES))}

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        action, greedy, dist = self._choose(stage, learning)
        heading = actions.algorithmic_heading(
            action,
            stage.block,
            stage.ranges,
            stage.kinds,
            stage.neighbour_state,
            stage.carrying,
            stage.course,
            stage.uniforms[:, 3],
            self.config.avoidance.dynamic_window_clearance,
        )
        return Choice(action, heading, dist, greedy)
