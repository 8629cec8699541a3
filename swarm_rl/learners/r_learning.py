"""R-learning (Schwartz 1993), average-reward, over the full state of one robot.

Schwartz's update after taking a in s, receiving r and reaching s':

    R(s, a) <- R(s, a) + alpha [r - rho + max_a' R(s', a') - R(s, a)]
    rho     <- rho + beta [r - rho + max_a' R(s', a') - max_a R(s, a)]   (a greedy)

The paper uses "a myopic version" with alpha = epsilon = 0.1. This
project's reading (docs/model.md): *myopic drops the look-ahead*, the
``max_a' R(s', a')`` term. A stage's successor is the next collision, many
seconds of foraging later, which the avoidance action barely influences;
the myopic learner values an action by its own stage's reward relative to
the average:

    R(s, a) <- R(s, a) + alpha [r - rho - R(s, a)]
    rho     <- rho + beta [r - rho]                                  (a greedy)

(With the look-ahead dropped, Schwartz's rho rule would leave rho
undetermined, so rho becomes the average reward of greedy stages.)
``myopic: false`` keeps Schwartz's full rule. Both the R and rho updates
use the values from before this update. Actions are epsilon-greedy while
learning and greedy in evaluation.

Tables: ``values (B, S, A)`` relative action values, ``rho (B,)``.
"""

from __future__ import annotations

import numpy as np

from .common import epsilon_greedy


class RLearning:
    """A batch of B robots, each with one R-learner over S states and A actions."""

    def __init__(
        self, robots: int, states: int, actions: int, alpha: float, beta: float, myopic: bool
    ) -> None:
        self.alpha = alpha
        self.beta = beta
        self.myopic = myopic
        self.values = np.zeros((robots, states, actions))
        """Relative action values R(s, a) per robot."""
        self.rho = np.zeros(robots)
        """Average reward estimate per robot."""

    @staticmethod
    def table_shapes(robots: int, states: int, actions: int) -> dict:
        """Name -> (shape, dtype) of every stored array."""
        return {
            "values": ((robots, states, actions), np.dtype(np.float64)),
            "rho": ((robots,), np.dtype(np.float64)),
        }

    def arrays(self) -> dict[str, np.ndarray]:
        """The learner state, by name."""
        return {"values": self.values, "rho": self.rho}

    def choose(
        self, rows: np.ndarray, states: np.ndarray, epsilon: float, uniforms: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Epsilon-greedy actions for robots `rows` (M,) in `states` (M,).

        uniforms (M, 3) in [0, 1) (see `epsilon_greedy`); pass epsilon 0 for
        the greedy evaluation policy. Returns actions (M,), greedy (M,) bool,
        distributions (M, A).
        """
        return epsilon_greedy(self.values[rows, states], epsilon, uniforms)

    def update(
        self,
        rows: np.ndarray,
        states: np.ndarray,
        actions: np.ndarray,
        rewards: np.ndarray,
        next_states: np.ndarray,
        greedy: np.ndarray,
    ) -> None:
        """One R-learning step per robot `rows` (M,) distinct, for (s, a, r, s') each (M,).

        `greedy` (M,) bool: whether a was a greedy action when chosen (rho
        learns only from those, as in Schwartz 1993).
        """
        old = self.values[rows, states, actions]
        best_here = self.values[rows, states].max(axis=1)
        rho = self.rho[rows]
        if self.myopic:
            target = rewards - rho
            rho_step = rewards - rho
        else:
            best_next = self.values[rows, next_states].max(axis=1)
            target = rewards - rho + best_next
            rho_step = rewards - rho + best_next - best_here
        # R(s,a) <- R(s,a) + alpha [target - R(s,a)]
        self.values[rows, states, actions] = old + self.alpha * (target - old)
        self.rho[rows] = np.where(greedy, rho + self.beta * rho_step, rho)
