"""Continuous-time Q-learning over the full state of one robot.

The paper: "an adaptation for Q-Learning to accommodate for differences in
the amount of time that passed at every step. The learning rate for step t
is alpha_t = 1 - exp(-lambda tau), where tau is the duration of the stage."
The discount is left open; this project's reading (docs/model.md) uses the
semi-Markov form with a discount per second, so a long stage discounts its
successor more:

    alpha_tau = 1 - exp(-lambda tau)
    Q(s, a) <- Q(s, a) + alpha_tau [r + exp(-d tau) max_a' Q(s', a') - Q(s, a)]

with tau = C_k + P_k seconds, d the discount rate (1/s). Epsilon-greedy
while learning, greedy in evaluation.

Table: ``values (B, S, A)``.
"""

from __future__ import annotations

import numpy as np

from swarm_contracts import fmath

from .common import epsilon_greedy


class QLearningCT:
    """A batch of B robots, each with one continuous-time Q-learner over S states, A actions."""

    def __init__(
        self, robots: int, states: int, actions: int, lam: float, discount_rate: float
    ) -> None:
        self.lam = lam
        self.discount_rate = discount_rate
        self.values = np.zeros((robots, states, actions))
        """Action values Q(s, a) per robot."""

    @staticmethod
    def table_shapes(robots: int, states: int, actions: int) -> dict:
        """Name -> (shape, dtype) of every stored array."""
        return {"values": ((robots, states, actions), np.dtype(np.float64))}

    def arrays(self) -> dict[str, np.ndarray]:
        """The learner state, by name."""
        return {"values": self.values}

    def choose(
        self, rows: np.ndarray, states: np.ndarray, epsilon: float, uniforms: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Epsilon-greedy actions (M,), greedy flags (M,), distributions (M, A)."""
        return epsilon_greedy(self.values[rows, states], epsilon, uniforms)

    def update(
        self,
        rows: np.ndarray,
        states: np.ndarray,
        actions: np.ndarray,
        rewards: np.ndarray,
        next_states: np.ndarray,
        durations: np.ndarray,
    ) -> None:
        """One step per robot `rows` (M,) distinct for (s, a, r, s', tau) each (M,), tau in s."""
        old = self.values[rows, states, actions]
        best_next = self.values[rows, next_states].max(axis=1)
        # alpha_t = 1 - exp(-lambda tau)  (paper, Section 5.2)
        durations = np.asarray(durations, dtype=float)
        alpha = 1.0 - fmath.exp(-self.lam * durations)
        target = rewards + fmath.exp(-self.discount_rate * durations) * best_next
        self.values[rows, states, actions] = old + alpha * (target - old)
