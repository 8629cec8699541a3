"""The council: fuses the 8 learners' votes into one distribution (paper Algorithm 1).

Every vote d (a heading index, ``d * 45`` degrees) adds to each direction A_i
the weight ``exp(-1/2 (diff / sigma)^2)``, diff the circular difference
between d and A_i; the sum is normalised to a distribution P and the action
sampled from P. Algorithm 1 states sigma = 2 with differences in degrees,
which gives neighbouring directions (45 degrees away) a weight of about
1e-110: practically a vote count. ``sigma_unit: step`` measures the
differences in 45-degree steps instead, so sigma = 2 spreads each vote over
its neighbours as the paper's text describes. Both are kept (docs/model.md).
"""

from __future__ import annotations

import numpy as np

from swarm_contracts import fmath
from swarm_contracts.types import SENSORS

from .encodings import CLEAR_SECTOR, SIGMA_STEP, SIGMA_UNIT

DIRECTIONS = SENSORS  # a vote is a sensor's direction
ANGLES_DEG = np.arange(DIRECTIONS) * 45.0
_OWN_DIRECTION = np.arange(DIRECTIONS, dtype=np.int64)[None, :]
_AHEAD = np.zeros((1, DIRECTIONS), dtype=np.int64)  # vectorial action 0: keep going


def clear_votes(clear_vote: int) -> np.ndarray:
    """(1, 8) the fixed votes of clear sensors' learners under ``council.clear_vote``'s code
    (`swarm_rl.encodings.CLEAR_VOTE`): each sensor's own direction, or the robot's heading."""
    return _OWN_DIRECTION if clear_vote == CLEAR_SECTOR else _AHEAD


def kernel(sigma: float, unit: str) -> np.ndarray:
    """(8, 8) weights: row d is what one vote for direction d adds to each direction."""
    step = SIGMA_UNIT.code(unit) == SIGMA_STEP  # ValueError for another unit
    if not sigma > 0:
        raise ValueError(f"council sigma must be positive, got {sigma!r}")
    diff = np.abs(ANGLES_DEG[:, None] - ANGLES_DEG[None, :])
    diff = np.where(diff > 180.0, 360.0 - diff, diff)
    if step:
        diff = diff / 45.0
    return fmath.exp(-0.5 * (diff / sigma) ** 2)


def distribution(votes: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Fused distributions (M, 8) from votes (M, L) heading indices and `kernel` weights."""
    # ufunc reductions directly: these arrays are tiny and called once per stage
    # the sum over the votes of their rows, votes in order (as a reduction over
    # axis 1 of weights[votes] adds them); the vote-major gather is faster
    fused = np.add.reduce(weights[votes.T], axis=0)
    return fused / np.add.reduce(fused, axis=1, keepdims=True)


def weighted_distribution(
    votes: np.ndarray, weights: np.ndarray, vote_weights: np.ndarray
) -> np.ndarray:
    """`distribution` with each vote (M, L) counted `vote_weights` (M, L) times (>= 0,
    a row of zero weights counts every vote once): ``blocked_weight: confidence``."""
    none = np.add.reduce(vote_weights, axis=1, keepdims=True) <= 0.0
    vote_weights = np.where(none, 1.0, vote_weights)
    fused = np.add.reduce(weights[votes.T] * vote_weights.T[:, :, None], axis=0)
    return fused / np.add.reduce(fused, axis=1, keepdims=True)


def confidence_weights(block: np.ndarray, seen: np.ndarray, half: float) -> np.ndarray:
    """Vote weights (M, 8): 1 for a clear sensor, (8 / m) n / (n + half) for each of the m
    blocked sensors, n (M, 8) the stages its learner has seen in its state."""
    m = np.maximum(np.add.reduce(block, axis=1, keepdims=True), 1)
    sure = seen / (seen + half)
    return np.where(block, (DIRECTIONS / m) * sure, 1.0)


def sample(probabilities: np.ndarray, uniforms: np.ndarray) -> np.ndarray:
    """Inverse-CDF draws (M,) from distributions (M, K) with uniforms (M,) in [0, 1)."""
    cdf = np.add.accumulate(probabilities, axis=1)
    target = uniforms * cdf[:, -1]
    choice = np.add.reduce(cdf <= target[:, None], axis=1)
    return np.minimum(choice, probabilities.shape[1] - 1)
