"""The learners, one module each, batched over robots: tables are arrays (B, ...)."""

from .ct_ucb1 import CTUCB1
from .q_learning_ct import QLearningCT
from .r_learning import RLearning

__all__ = ["CTUCB1", "QLearningCT", "RLearning"]
