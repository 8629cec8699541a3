"""Stage rewards (paper Section 3, Eq. 3 and 4), vectorised over stages.

C is the stage's collision time (from the stage's start until the robot is
clear), P its productive time (from then until the next stage begins), both
in seconds, n the number of robots in the collision at the stage's start.

`reward` gives the value in the reward's own convention (what a
DecisionRecord reports); `utility` gives what the learners maximise: the
reward itself for delta and omega, minus the cost for ei.
"""

from __future__ import annotations

import numpy as np

from .config import RewardConfig
from .encodings import REWARD, REWARD_DELTA, REWARD_EI, REWARD_OMEGA, REWARD_PROGRESS

REWARDS = REWARD.names


def delta(c: np.ndarray, p: np.ndarray, n: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    """Difference reward, seconds.

    Eq. 4: Delta_k = beta P_k - alpha C_k - (n - 1)(alpha + beta) Cbar_k, where
    Cbar_k, the robot's estimate of the others' collision time, is its own C_k
    (it cannot observe theirs; docs/model.md).
    """
    cbar = c
    return beta * p - alpha * c - (n - 1) * (alpha + beta) * cbar


def omega(c: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Self-interest reward, seconds. Eq. 3: omega_k = P_k - C_k."""
    return p - c


def ei(c: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Stage overhead EI = C_k / (C_k + P_k), a dimensionless cost in [0, 1]."""
    total = c + p
    return np.divide(c, total, out=np.zeros_like(total, dtype=float), where=total > 0)


def reward(
    config: RewardConfig,
    c: np.ndarray,
    p: np.ndarray,
    n: np.ndarray,
    progress: np.ndarray | None = None,
) -> np.ndarray:
    """The configured reward of stages (M,) from C, P (M,) s, n (M,) and, for the
    progress reward, the stages' progress along the course (M,) m."""
    kind = REWARD.code(config.kind)
    if kind == REWARD_PROGRESS:
        if progress is None:
            raise ValueError("the progress reward needs the stages' progress")
        return progress
    if kind == REWARD_DELTA:
        return delta(c, p, n, config.alpha, config.beta)
    if kind == REWARD_OMEGA:
        return omega(c, p)
    return ei(c, p)


def utility(config: RewardConfig, value: np.ndarray) -> np.ndarray:
    """What the learners maximise, from `reward`'s value: -cost for ei, else the reward."""
    return -value if REWARD.code(config.kind) == REWARD_EI else value


def is_rate(config: RewardConfig) -> bool:
    """True when the reward is already per unit time (ei), so CT-UCB1 must not divide by tau."""
    return REWARD.code(config.kind) == REWARD_EI
