"""The fixed-point modular learner for one robot in plain Python ints: the scalar reference.

Written straight from docs/model.md, section "The fixed-point modular
learner", one function per rule, so that it reads top to bottom beside the
spec; the batched mode (`swarm_rl.fixedpoint.learner`) and the C library
(`firmware/`, the same API: `Config` ~ sl_config, `Learner.decide` ~
sl_decide, `Learner.learn` ~ sl_learn) must agree with it bit for bit.
`replay` runs a trace file's inputs through it. Only the tables come from
`arith` (they are checked against the committed C header), and the settings'
codes from `swarm_rl.encodings` (as the C library's come from the header
generated from it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..encodings import BONUS_RANGE, CLEAR_SECTOR, CREDIT_VOTE, REWARD_DELTA, REWARD_OMEGA
from .arith import INV_SQRT, LN, LN2_Q

_LN = [int(v) for v in LN]
_INV_SQRT = [int(v) for v in INV_SQRT]
U64 = (1 << 64) - 1
INT32_MIN, INT32_MAX = -(1 << 31), (1 << 31) - 1
INF = 1 << 62  # beyond any int32 value or value + bonus


@dataclass(frozen=True)
class Config:
    """sl_config: the trace's C record (Q16.16 settings and enums)."""

    states: int
    rate_q: int
    exploration_q: int
    alpha_q: int
    beta_q: int
    reward: int  # the codes of swarm_rl.encodings: REWARD_*
    bonus_scale: int  # BONUS_*
    credit: int  # CREDIT_*
    clear_vote: int  # CLEAR_*
    w: tuple[int, int, int, int, int]


# ---------------------------------------------------------------- Functions


def tdiv(a: int, b: int) -> int:
    """Division truncating toward zero (C99 /)."""
    q = abs(a) // abs(b)
    return q if (a < 0) == (b < 0) else -q


def ln_q(n: int) -> int:
    k = n.bit_length() - 1
    i = (n << (8 - k)) - 256 if k <= 8 else (n >> (k - 8)) - 256
    return k * LN2_Q + _LN[i]


def inv_sqrt_q(n: int) -> int:
    if n < 256:
        return _INV_SQRT[n]
    j = 1
    while (n >> (2 * j)) >= 256:
        j += 1
    return _INV_SQRT[n >> (2 * j)] >> j


def sqrt_q(x: int) -> int:
    return math.isqrt(x << 16)  # floor(sqrt(x << 16)), exact


# ---------------------------------------------------------------- Random numbers


class PCG32:
    """pcg32_random_r, seeded as pcg32_srandom_r(initstate, initseq)."""

    def __init__(self, initstate: int, initseq: int) -> None:
        self.state, self.inc = 0, ((initseq << 1) | 1) & U64
        self.next()
        self.state = (self.state + initstate) & U64
        self.next()

    def next(self) -> int:
        old = self.state
        self.state = (old * 6364136223846793005 + self.inc) & U64
        xorshifted = (((old >> 18) ^ old) >> 27) & 0xFFFFFFFF
        rot = old >> 59
        return ((xorshifted >> rot) | (xorshifted << ((-rot) & 31))) & 0xFFFFFFFF


# ---------------------------------------------------------------- The learner


class Learner:
    """One robot: 8 learners x S states x 8 arms, the bonus statistics, the generator."""

    def __init__(self, config: Config, initstate: int, initseq: int) -> None:
        self.cfg = config
        self.value = [[[0] * 8 for _ in range(config.states)] for _ in range(8)]
        self.count = [[[0] * 8 for _ in range(config.states)] for _ in range(8)]
        self.x_min, self.x_max = INT32_MAX, INT32_MIN
        self.n_s, self.mean, self.m2 = 0, 0, 0
        self.scale_q = 65536
        self.stage = None  # (states, votes, action): the remembered stage
        self.rng = PCG32(initstate, initseq)

    def decide(self, states: list[int], block_mask: int, learning: bool) -> tuple[int, list]:
        """sl_decide: the action and the 8 votes."""
        r1, r2 = self.rng.next(), self.rng.next()
        votes = []
        for l in range(8):  # noqa: E741 (the spec's name)
            if not (block_mask >> l) & 1:
                votes.append(l if self.cfg.clear_vote == CLEAR_SECTOR else 0)
            else:
                votes.append(self._vote(l, states[l], (r1 >> (3 * l)) & 7, learning))
        f = [sum(self.cfg.w[min(abs(v - i), 8 - abs(v - i))] for v in votes) for i in range(8)]
        u = (r2 * sum(f)) >> 32
        action, total = 0, f[0]
        while total <= u:
            action += 1
            total += f[action]
        self.stage = (list(states), votes, action)
        return action, votes

    def _vote(self, l: int, s: int, offset: int, learning: bool) -> int:  # noqa: E741
        value, count = self.value[l][s], self.count[l][s]
        if not learning:
            keys = [value[a] if count[a] > 0 else -INF for a in range(8)]
        elif min(count) == 0:
            keys = [INF if count[a] == 0 else 0 for a in range(8)]
        else:
            n = sum(count)
            big_a = (self.scale_q * self.cfg.exploration_q) >> 16
            big_l = sqrt_q(2 * ln_q(n))
            big_b = (big_a * big_l) >> 16
            keys = [value[a] + ((big_b * inv_sqrt_q(count[a])) >> 16) for a in range(8)]
        order = [(offset + k) % 8 for k in range(8)]
        best = max(keys)
        return next(a for a in order if keys[a] == best)

    def learn(self, c: int, p: int, n: int) -> None:
        """sl_learn: the remembered stage lasted C = c ms, P = p ms, with n robots."""
        cfg = self.cfg
        tau = c + p
        if cfg.reward == REWARD_DELTA:
            u = (cfg.beta_q * p - cfg.alpha_q * c - (n - 1) * (cfg.alpha_q + cfg.beta_q) * c) >> 16
            x = tdiv(u << 16, tau)
        elif cfg.reward == REWARD_OMEGA:
            x = tdiv((p - c) << 16, tau)
        else:
            x = -((c << 16) // tau)
        states, votes, action = self.stage
        for l in range(8):  # noqa: E741
            arm = votes[l] if cfg.credit == CREDIT_VOTE else action
            s = states[l]
            if self.count[l][s][arm] == 0:
                self.value[l][s][arm] = x
            else:
                old = self.value[l][s][arm]
                self.value[l][s][arm] = old + ((cfg.rate_q * (x - old)) >> 16)
            self.count[l][s][arm] = min(self.count[l][s][arm] + 1, 65535)
        self._scale(x)

    def _scale(self, x: int) -> None:
        if self.cfg.bonus_scale == BONUS_RANGE:
            self.x_min, self.x_max = min(self.x_min, x), max(self.x_max, x)
            spread = self.x_max - self.x_min
            self.scale_q = spread if spread > 0 else 65536
            return
        self.n_s += 1
        d = x - self.mean
        self.mean += tdiv(d, self.n_s)
        self.m2 += (d * (x - self.mean)) >> 16
        sd = sqrt_q(self.m2 // self.n_s)
        self.scale_q = 2 * sd if sd > 0 else 65536


# ---------------------------------------------------------------- Traces


def replay(records: list[str]) -> list[tuple[int, list[int]]]:
    """The (action, votes) of every D record of a trace (records without comments)."""
    config, robot, out = None, None, []
    for record in records:
        kind, *fields = record.split()
        values = [int(v) for v in fields]
        if kind == "C":
            config = Config(*values[:9], w=tuple(values[9:14]))
        elif kind == "R":
            robot = Learner(config, values[1], values[2])
        elif kind == "D":
            out.append(robot.decide(values[1:9], values[9], bool(values[0])))
        elif kind == "L":
            robot.learn(*values)
    return out
