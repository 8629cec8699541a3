"""Continuous-time UCB1: the bandit of each sensor learner of the modular method.

The paper cites an unpublished thesis for "continuous-time UCB1" with a
learning rate of 0.1. This project's reading (docs/model.md):

- an arm's value is an exponentially weighted mean of the stage's reward per
  unit time, ``x_k = r_k / (C_k + P_k)`` (stages differ in length, so a
  reward rate compares them fairly; ei is already a fraction of time and is
  used as it is); the first sample initialises the value, later ones move
  it by the learning rate:  ``v <- v + rate * (x_k - v)``;
- an arm is chosen by UCB1 with the bonus scaled to the spread of the
  observed rates (UCB1's bound assumes rewards in [0, 1]):
  ``score_a = v_a + c * scale * sqrt(2 ln n / n_a)``,
  untried arms first, ties broken by the robot's own draw. ``scale`` is
  ``bonus_scale: range``: x_max - x_min of every rate the robot has seen (one
  outlier sets it for good), or ``bonus_scale: std``: twice the running
  standard deviation of those rates (Welford's algorithm), which equals the
  range for a reward of two equally likely values and moves by O(1/n) per
  outlier;
- in evaluation (learning off) the choice is greedy: the best tried arm.

Tables are per robot b, learner (sensor) l, learner state s and arm a:
``values (B, L, S, A)`` and ``counts (B, L, S, A)``.
"""

from __future__ import annotations

import numpy as np

from swarm_contracts import fmath

from ..encodings import BONUS_SCALE, BONUS_STD
from .common import argmax_rotated


class CTUCB1:
    """A batch of B robots, each with L independent CT-UCB1 learners over S states, A arms."""

    def __init__(
        self,
        robots: int,
        learners: int,
        states: int,
        arms: int,
        rate: float,
        exploration: float,
        bonus_scale: str = "range",
    ) -> None:
        std = BONUS_SCALE.code(bonus_scale) == BONUS_STD  # ValueError if neither
        self.rate = rate
        self.exploration = exploration
        self.bonus_scale = bonus_scale
        self.values = np.zeros((robots, learners, states, arms))
        """Exponentially weighted mean reward rate per (robot, learner, state, arm)."""
        self.counts = np.zeros((robots, learners, states, arms), dtype=np.int64)
        """Pulls per (robot, learner, state, arm)."""
        self.rate_min = np.full(robots, np.inf)
        """Smallest reward rate seen by each robot (scales the bonus)."""
        self.rate_max = np.full(robots, -np.inf)
        """Largest reward rate seen by each robot."""
        self.rate_stats = np.zeros((robots, 3)) if std else None
        """bonus_scale std: per robot (samples, mean, sum of squared deviations) of the rates."""
        # flat views for cheap gathers (the tables are only ever changed in place)
        self._arms = arms
        self._robot_stride = learners * states
        self._learner_offset = np.arange(learners) * states
        self._values_by_cell = self.values.reshape(-1, arms)
        self._counts_by_cell = self.counts.reshape(-1, arms)

    @staticmethod
    def table_shapes(
        robots: int, learners: int, states: int, arms: int, bonus_scale: str = "range"
    ) -> dict:
        """Name -> (shape, dtype) of every stored array, for saving and memory accounting."""
        shapes = {
            "values": ((robots, learners, states, arms), np.dtype(np.float64)),
            "counts": ((robots, learners, states, arms), np.dtype(np.int64)),
            "rate_min": ((robots,), np.dtype(np.float64)),
            "rate_max": ((robots,), np.dtype(np.float64)),
        }
        if BONUS_SCALE.code(bonus_scale) == BONUS_STD:
            shapes["rate_stats"] = ((robots, 3), np.dtype(np.float64))
        return shapes

    def arrays(self) -> dict[str, np.ndarray]:
        """The learner state, by name (the arrays themselves, not copies)."""
        arrays = {
            "values": self.values,
            "counts": self.counts,
            "rate_min": self.rate_min,
            "rate_max": self.rate_max,
        }
        if self.rate_stats is not None:
            arrays["rate_stats"] = self.rate_stats
        return arrays

    def _scale(self, rows: np.ndarray) -> np.ndarray:
        """The bonus scale (M,) of robots `rows` (1 until two different rates were seen)."""
        if self.rate_stats is None:
            spread = self.rate_max[rows] - self.rate_min[rows]
        else:
            n, _, m2 = self.rate_stats[rows].T
            spread = 2.0 * np.sqrt(m2 / np.maximum(n, 1.0))
        return np.where(spread > 0, spread, 1.0)

    def _cells(self, rows: np.ndarray, states: np.ndarray) -> np.ndarray:
        """Flat (robot, learner, state) cell index (M, L) of `rows` (M,) in `states` (M, L)."""
        return rows[:, None] * self._robot_stride + self._learner_offset + states

    def choose(
        self,
        rows: np.ndarray,
        states: np.ndarray,
        offsets: np.ndarray,
        greedy: bool,
        learners: np.ndarray | None = None,
    ) -> np.ndarray:
        """Every learner's arm (M, L) for robots `rows` (M,) in `states` (M, L).

        `offsets` (M, L) ints in 0..A-1 break ties (the robot's own draws).
        With `learners`, only some learners choose: rows, learners, states and
        offsets are then all (K,), one per (robot, learner), and so is the
        result (each learner's choice is independent of the others').
        """
        if learners is None:
            cells = self._cells(rows, states)
        else:
            cells = rows * self._robot_stride + self._learner_offset[learners] + states
        value = self._values_by_cell[cells]  # (M, L, A) or (K, A)
        count = self._counts_by_cell[cells]
        tried = count > 0
        if greedy:
            # best tried arm; a learner that tried none ties all arms
            return argmax_rotated(np.where(tried, value, -np.inf), offsets)
        # UCB1: v_a + c (x_max - x_min) sqrt(2 ln n / n_a); untried arms first
        scale = self._scale(rows)
        scale *= self.exploration
        log_n = fmath.log_count(np.maximum(np.add.reduce(count, axis=-1), 1))
        log_n *= 2.0
        # the same operations as v + scale * sqrt(2 ln n / max(n_a, 1)), in place
        bonus = np.divide(log_n[..., None], np.maximum(count, 1))
        np.sqrt(bonus, out=bonus)
        bonus *= scale.reshape(scale.shape + (1,) * (count.ndim - 1))
        bonus += value
        return argmax_rotated(np.where(tried, bonus, np.inf), offsets)

    def update(
        self, rows: np.ndarray, states: np.ndarray, arms: np.ndarray, rate_sample: np.ndarray
    ) -> None:
        """Fold one stage's reward rate (M,) into arm `arms` of each learner.

        rows (M,) distinct robots; states (M, L) each learner's state in the
        stage; arms (M, L), or (M, 1) for one arm for all learners.
        Exponentially weighted mean: v <- v + rate * (x - v), the first sample
        initialising v.
        """
        flat = self._cells(rows, states) * self._arms + arms
        values = self.values.reshape(-1)
        counts = self.counts.reshape(-1)
        old = values[flat]
        pulls = counts[flat]
        sample = rate_sample[:, None]
        values[flat] = np.where(pulls == 0, sample, old + self.rate * (sample - old))
        counts[flat] = pulls + 1  # the cells are distinct (rows and learners are)
        self.rate_min[rows] = np.minimum(self.rate_min[rows], rate_sample)
        self.rate_max[rows] = np.maximum(self.rate_max[rows], rate_sample)
        if self.rate_stats is not None:
            # Welford's running mean and sum of squared deviations, one sample per robot
            stats = self.rate_stats[rows]
            n = stats[:, 0] + 1.0
            delta = rate_sample - stats[:, 1]
            mean = stats[:, 1] + delta / n
            stats[:, 2] += delta * (rate_sample - mean)
            stats[:, 0], stats[:, 1] = n, mean
            self.rate_stats[rows] = stats
