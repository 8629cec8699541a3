"""The fixed-point CT-UCB1 learners and the integer council, batched over robots.

The same batch-first shape as `swarm_rl.learners.ct_ucb1.CTUCB1`: per robot
b, learner (sensor) l, state s and arm a, ``values (B, L, S, A)`` int32
Q16.16 and ``counts (B, L, S, A)`` uint16 (saturating at 65535). The arrays
are stored in the exact widths of docs/model.md ("State per robot"), so the
memory table counts what a microcontroller keeps; the arithmetic runs in
int64 (the spec's 64-bit intermediates). Every rule is the spec's, section
"The fixed-point modular learner": Decision steps 2-4, Update steps 2-4.
"""

from __future__ import annotations

import numpy as np

from swarm_contracts.types import SENSORS

from ..encodings import BONUS_RANGE, BONUS_SCALE, REWARD, REWARD_DELTA, REWARD_EI, REWARD_OMEGA
from ..learners.common import argmax_rotated
from . import pcg32
from .arith import COUNT_MAX, INT32_MAX, INT32_MIN, ONE, inv_sqrt_q, ln_q, sqrt_q
from .arith import tdiv_positive as tdiv  # every divisor here is > 0

_BIG = np.int64(1) << 62  # plus / minus infinity of the keys (values are int32)
_DIRECTIONS = SENSORS  # the votes' and actions' directions are the sensors'
_STEPS = np.abs(np.arange(_DIRECTIONS)[:, None] - np.arange(_DIRECTIONS)[None, :])
DISTANCE = np.minimum(_STEPS, _DIRECTIONS - _STEPS)
"""(8, 8) circular distance in 45-degree steps between a vote and a direction."""


_INV_SQRT_COUNTS = inv_sqrt_q(np.arange(COUNT_MAX + 1))
"""inv_sqrt_q(count) for every count (0 -> 0): the function's own values, looked up."""
_ROOTS = [np.zeros(0, dtype=np.int64)]  # sqrt_q(2 ln_q(n)) for n < len, grown by doubling


def bonus_root(n: np.ndarray) -> np.ndarray:
    """L = sqrt_q(2 ln_q(n)) for sums of counts n >= 1: the exact functions' values, cached."""
    top = int(n.max(initial=1))
    if top >= len(_ROOTS[0]):
        size = 1 << top.bit_length()
        _ROOTS[0] = sqrt_q(2 * ln_q(np.arange(1, size + 1)))  # index n - 1
    return _ROOTS[0][n - 1]


def reward_rate(
    kind: int, c_ms: np.ndarray, p_ms: np.ndarray, n: np.ndarray, alpha_q: int, beta_q: int
) -> np.ndarray:
    """The stage's reward rate x (M,) Q16.16 int64 from C, P (ms) and n (Update step 2) under
    reward `kind` (its code, `encodings.REWARD`)."""
    c = np.asarray(c_ms, dtype=np.int64)
    p = np.asarray(p_ms, dtype=np.int64)
    tau = c + p
    if kind == REWARD_DELTA:
        n = np.asarray(n, dtype=np.int64)
        # beta p - alpha c - (n - 1)(alpha + beta) c, the same integer with fewer steps
        u = (beta_q * p - (alpha_q + (n - 1) * (alpha_q + beta_q)) * c) >> 16
        return tdiv(u << 16, tau)
    if kind == REWARD_OMEGA:
        return tdiv((p - c) << 16, tau)
    if kind == REWARD_EI:
        return -((c << 16) // tau)  # c >= 0, tau > 0: floor is truncation
    raise ValueError(f"reward kind must be a code of {REWARD.names}, got {kind!r}")


def council_rows(weights: np.ndarray) -> np.ndarray:
    """(8, 8) int64: row d is what one vote for direction d adds to each F_i, W[dist(d, i)]."""
    return np.asarray(weights, dtype=np.int64)[DISTANCE]


def council(votes: np.ndarray, rows: np.ndarray, r2: np.ndarray) -> tuple:
    """The council's F (M, 8) int64 and action (M,) from votes (M, L) and draws r2 (M,).

    F_i = sum over l of W[dist(vote_l, i)] (`rows` = `council_rows(W)`); T = sum F_i;
    u = (r2 T) >> 32; the action is the smallest i with F_0 + ... + F_i > u
    (Decision steps 3-4).
    """
    fused = np.add.reduce(rows[votes.T], axis=0)
    cdf = np.add.accumulate(fused, axis=1)
    u = (r2 * cdf[:, -1]) >> 32
    return fused, np.add.reduce(cdf <= u[:, None], axis=1)


class FixedCTUCB1:
    """A batch of B robots, each with L fixed-point CT-UCB1 learners over S states, A arms.

    rate_q and exploration_q are Q16.16 (`arith.quantise` of ``ucb.rate`` and
    ``ucb.exploration``). Each robot's PCG32 generator lives here too (its
    state is learner state); `seed` gives it the robots' (seed, id) streams.
    """

    def __init__(
        self,
        robots: int,
        learners: int,
        states: int,
        arms: int,
        rate_q: int,
        exploration_q: int,
        bonus_scale: str = "range",
    ) -> None:
        self._range = BONUS_SCALE.code(bonus_scale) == BONUS_RANGE  # ValueError if neither
        self.rate_q, self.exploration_q, self.bonus_scale = rate_q, exploration_q, bonus_scale
        shapes = self.table_shapes(robots, learners, states, arms, bonus_scale)
        self._arrays = {name: np.zeros(shape, dtype) for name, (shape, dtype) in shapes.items()}
        a = self._arrays
        self.values, self.counts, self.scale = a["values"], a["counts"], a["scale"]
        self.scale[:] = ONE
        if self._range:
            a["rate_min"][:] = INT32_MAX
            a["rate_max"][:] = INT32_MIN
        self.pcg_state, self.pcg_inc = a["pcg_state"], a["pcg_inc"]
        self._arms = arms
        self._robot_stride = learners * states
        self._learner_offset = np.arange(learners) * states

    @staticmethod
    def table_shapes(
        robots: int, learners: int, states: int, arms: int, bonus_scale: str = "range"
    ) -> dict:
        """Name -> (shape, dtype) of every stored array (the spec's state per robot)."""
        table = (robots, learners, states, arms)
        shapes = {
            "values": (table, np.dtype(np.int32)),
            "counts": (table, np.dtype(np.uint16)),
            "scale": ((robots,), np.dtype(np.int32)),
        }
        if BONUS_SCALE.code(bonus_scale) == BONUS_RANGE:
            shapes["rate_min"] = ((robots,), np.dtype(np.int32))
            shapes["rate_max"] = ((robots,), np.dtype(np.int32))
        else:
            shapes["stat_n"] = ((robots,), np.dtype(np.uint32))
            shapes["stat_mean"] = ((robots,), np.dtype(np.int32))
            shapes["stat_m2"] = ((robots,), np.dtype(np.int64))
        shapes["pcg_state"] = ((robots,), np.dtype(np.uint64))
        shapes["pcg_inc"] = ((robots,), np.dtype(np.uint64))
        return shapes

    def arrays(self) -> dict[str, np.ndarray]:
        """The learner state, by name (the arrays themselves, not copies)."""
        return self._arrays

    def seed(self, seeds: np.ndarray, robot_ids: np.ndarray) -> None:
        """Seed each row's PCG32 from its world's seed and its robot id (spawn key 2)."""
        pairs = np.array(
            [pcg32.seed_pair(s, i) for s, i in zip(seeds, robot_ids, strict=True)],
            dtype=np.uint64,
        ).reshape(-1, 2)
        self.pcg_state[:], self.pcg_inc[:] = pcg32.srandom(pairs[:, 0], pairs[:, 1])

    def draws(self, rows: np.ndarray) -> np.ndarray:
        """The decision's two outputs (M, 2) int64, r1 and r2, of robots `rows` (M,)."""
        return pcg32.draw(self.pcg_state, self.pcg_inc, rows, 2)

    def choose(
        self,
        rows: np.ndarray,
        learners: np.ndarray,
        states: np.ndarray,
        offsets: np.ndarray,
        greedy: bool,
    ) -> np.ndarray:
        """The votes (K,) of learners `learners` (K,) of robots `rows` (K,) in `states` (K,).

        offsets (K,) in 0..7: the vote is the first arm with the largest key
        in the cyclic order offset, offset + 1, ... (Decision step 2).
        """
        cells = rows * self._robot_stride + self._learner_offset[learners] + states
        value = self.values.reshape(-1, self._arms)[cells]  # (K, A) int32
        count = self.counts.reshape(-1, self._arms)[cells]  # uint16
        tried = count > 0
        if greedy:
            key = np.where(tried, value, -_BIG)
        else:
            n = np.maximum(np.add.reduce(count, axis=1, dtype=np.int64), 1)
            a = (self.scale[rows].astype(np.int64) * self.exploration_q) >> 16
            b = (a * bonus_root(n)) >> 16
            bonus = (b[:, None] * _INV_SQRT_COUNTS[count]) >> 16  # 64-bit products
            bonus += value
            key = np.where(tried, bonus, _BIG)
        # the first largest key in the cyclic order offset, offset + 1, ...
        return argmax_rotated(key, offsets)

    def update(
        self, rows: np.ndarray, states: np.ndarray, arms: np.ndarray, rate: np.ndarray
    ) -> None:
        """Fold one stage's reward rate x (M,) Q16.16 into arm `arms` of every learner.

        rows (M,) distinct robots; states (M, L); arms (M, L), or (M, 1) for one
        arm for all learners (Update steps 3 and 4).
        """
        flat = (rows[:, None] * self._robot_stride + self._learner_offset + states) * self._arms
        flat = flat + arms
        values, counts = self.values.reshape(-1), self.counts.reshape(-1)
        old = values[flat]  # int32: x - old and the product below are int64
        pulls = counts[flat]  # uint16
        x = rate[:, None]
        values[flat] = np.where(pulls == 0, x, old + ((self.rate_q * (x - old)) >> 16))
        counts[flat] = np.minimum(pulls, COUNT_MAX - 1) + 1  # saturates at 65535, in uint16
        self._update_scale(rows, rate)

    def _update_scale(self, rows: np.ndarray, x: np.ndarray) -> None:
        """The bonus scale of `rows` after sample x (M,) (Update step 4)."""
        a = self._arrays
        if self._range:
            low = np.minimum(a["rate_min"][rows], x)
            high = np.maximum(a["rate_max"][rows], x)
            a["rate_min"][rows], a["rate_max"][rows] = low, high
            spread = high.astype(np.int64) - low
            self.scale[rows] = np.where(spread > 0, spread, ONE)
            return
        n = a["stat_n"][rows] + 1  # uint32, int64 below (x is int64)
        mean = a["stat_mean"][rows]
        d = x - mean
        mean = mean + tdiv(d, n)
        m2 = a["stat_m2"][rows] + ((d * (x - mean)) >> 16)
        a["stat_n"][rows], a["stat_mean"][rows], a["stat_m2"][rows] = n, mean, m2
        sd = sqrt_q(m2 // n)  # m2 >= 0, n > 0: floor is truncation
        self.scale[rows] = np.where(sd > 0, 2 * sd, ONE)
