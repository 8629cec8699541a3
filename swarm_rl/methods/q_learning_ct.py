"""Continuous-time Q-learning over the 256 full states, choosing among the 8 headings."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

from .. import actions
from ..config import QLearningCTConfig
from ..learners import QLearningCT
from ..states import FULL_STATES
from .base import Choice, StageInput, Transition
from .full_state import FullStateMethod

if TYPE_CHECKING:
    from swarm_contracts.configio import Config

    from ..config import RobotConfig


class QLearningCTMethod(FullStateMethod):
    """Continuous-time Q-learning over 256 states choosing among the 8 headings."""

    name = "q_learning_ct"
    label = "CT Q-learning"
    sections: ClassVar[dict[str, type[Config]]] = {"q_learning_ct": QLearningCTConfig}

    @classmethod
    def _table_shapes(cls, states: int) -> dict:
        return QLearningCT.table_shapes(1, states, cls.actions)

    def __init__(self, config: RobotConfig, robots: int) -> None:
        super().__init__(config, robots)
        cfg = config.q_learning_ct
        self.epsilon = cfg.epsilon
        self.learner = QLearningCT(robots, FULL_STATES, self.actions, cfg.lam, cfg.discount_rate)

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        action, greedy, dist = self._choose(stage, learning)
        return Choice(action, actions.vectorial_heading(action), dist, greedy)

    def learn(self, done: Transition) -> None:
        self.learner.update(
            done.rows,
            done.full_state,
            done.action,
            done.utility,
            done.next_full_state,
            done.duration,
        )
