"""The fixed-point modular method's tick compiled (numba), row by row.

`fixed_tick` is `swarm_rl.kernels.modular_tick` with the fixed-point stage
(``ucb.arithmetic: fixed``): sense, stage bookkeeping, then for the rows whose
stage begins close / learn (Update) / decide (Decision) / begin, then steer
and control, in one loop over the rows. The sensing, the stage book and the
steering are `swarm_rl.kernels`' own functions; this module adds the rules of
docs/model.md, "The fixed-point modular learner", for one robot at a time:
PCG32, ln_q, inv_sqrt_q, isqrt, sqrt_q, the CT-UCB1 keys with the tie rule,
the integer council, the reward rate, the value and count updates and the
bonus scale. They are exact integer arithmetic in int64 / uint64 (wrapping as
C's and numpy's do), stored in the tables' own widths (int32 values, uint16
counts, ...), so a row gets the bits of `swarm_rl.fixedpoint.learner`'s numpy
arrays and of `reference.py` (`test/robot/test_robot_core_paths.py`,
`bench/digest.py`).

The compiled cache lives beside this file (``cache=True``; `tools/setup.sh`
fills it, `warm_up`). numba checks a cache against its own file's time stamp
only, and `fixed_tick` inlines `swarm_rl.kernels`' functions: after a change
there, touch this file or clear ``__pycache__/kernels.*`` here (setup.sh's
hash watches both files).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from swarm_contracts.types import SENSORS

from .. import kernels as k
from ..encodings import (
    BONUS_RANGE,
    CLEAR_HEADING,
    CREDIT_EXECUTED,
    REWARD_DELTA,
    REWARD_OMEGA,
)
from ..kernels import STEP
from .arith import INV_SQRT, LN, LN2_Q, ONE

if TYPE_CHECKING:
    from .modular import Settings

__all__ = ["draw2", "fixed_tick", "ln_q", "sqrt_q", "warm_up"]

# the integer parameters `qp` of fixed_tick, by index (`parameters`); the four enums have the
# C library's codes (`sl_config`): reward 0 delta, 1 omega, 2 ei; bonus_scale 0 range, 1 std;
# credit 0 vote, 1 executed; clear_vote 0 sector, 1 heading
(
    Q_RATE,
    Q_EXPLORATION,
    Q_ALPHA,
    Q_BETA,
    Q_REWARD,
    Q_BONUS_SCALE,
    Q_CREDIT,
    Q_CLEAR_VOTE,
    Q_DT_MS,
) = range(9)
QP_SIZE = 9
TABLES = (
    "values",
    "counts",
    "scale",
    "rate_min",
    "rate_max",
    "stat_n",
    "stat_mean",
    "stat_m2",
    "pcg_state",
    "pcg_inc",
)
"""The learner arrays `fixed_tick` is given, in order (`FixedCTUCB1.arrays` names)."""
_BIG = np.int64(1) << np.int64(62)  # plus / minus infinity of the keys (learner._BIG)
_MULTIPLIER = np.uint64(6364136223846793005)  # pcg32.MULTIPLIER
_TOP32 = np.uint64(0xFFFFFFFF)
_LN = LN.astype(np.int64)
_INV_SQRT = INV_SQRT.astype(np.int64)
_LN2_Q = np.int64(LN2_Q)
_ONE = np.int64(ONE)


@njit(cache=True, inline="always")
def _output(old):
    """PCG32's XSH-RR output (as int64, 0 .. 2^32 - 1) of the state `old` (uint64)."""
    shifted = (((old >> np.uint64(18)) ^ old) >> np.uint64(27)) & _TOP32
    rot = old >> np.uint64(59)
    left = (np.uint64(32) - rot) & np.uint64(31)
    return np.int64(((shifted >> rot) | (shifted << left)) & _TOP32)


@njit(cache=True, inline="always")
def draw2(pcg_state, pcg_inc, b):
    """r1, r2: the decision's two PCG32 outputs of robot b, its state advanced twice
    (docs/model.md, "Random numbers"; `pcg32.draw` with count 2)."""
    old = pcg_state[b]
    inc = pcg_inc[b]
    nxt = old * _MULTIPLIER + inc
    pcg_state[b] = nxt * _MULTIPLIER + inc
    return _output(old), _output(nxt)


@njit(cache=True, inline="always")
def _floor_log2(n):
    """floor(log2 n) of an integer n >= 1."""
    k = 0
    while n >> np.int64(k + 1):
        k += 1
    return k


@njit(cache=True, inline="always")
def ln_q(n):
    """ln n in Q16.16 for 1 <= n (uint32 range): k LN2_Q + LN[i], the 8 mantissa bits after
    the leading one (docs/model.md, Functions; `arith.ln_q`)."""
    kk = _floor_log2(n)
    i = (n << np.int64(8 - kk)) if kk <= 8 else (n >> np.int64(kk - 8))
    return kk * _LN2_Q + _LN[i - 256]


@njit(cache=True, inline="always")
def _inv_sqrt_q(n):
    """1 / sqrt(n) in Q16.16, 1 <= n <= 65535: INV_SQRT[n >> 2j] >> j (`arith.inv_sqrt_q`)."""
    j = max((_floor_log2(n) - 6) // 2, 0)
    return _INV_SQRT[n >> np.int64(2 * j)] >> np.int64(j)


@njit(cache=True, inline="always")
def _isqrt(x):
    """floor(sqrt(x)) of an unsigned 64-bit x (uint64), exact: float64's correctly rounded
    sqrt, then one integer correction each way (`arith.isqrt`)."""
    r = np.uint64(min(np.floor(np.sqrt(np.float64(x))), 4294967295.0))
    if r * r > x:  # r <= 2^32 - 1: r * r does not wrap
        r -= np.uint64(1)
    up = r + np.uint64(1)
    if r < _TOP32 and up * up <= x:
        r = up
    return np.int64(r)


@njit(cache=True, inline="always")
def sqrt_q(x):
    """The Q16.16 square root of a Q16.16 x >= 0: isqrt(x << 16), the shift in 64 bits."""
    return _isqrt(np.uint64(x) << np.uint64(16))


@njit(cache=True, inline="always")
def _tdiv(a, b):
    """a / b truncated toward zero, for b > 0 (C99 `/`; `arith.tdiv_positive`)."""
    q = abs(a) // b
    return -q if a < 0 else q


@njit(cache=True, inline="always")
def _choose(values, counts, b, sensor, state, offset, greedy, scale, exploration, key):
    """The vote of learner `sensor` of robot b in `state` (Decision step 2): the first arm with
    the largest key in the cyclic order offset, offset + 1, ... (`FixedCTUCB1.choose`)."""
    arms = key.shape[0]
    if greedy:
        for a in range(arms):
            tried = counts[b, sensor, state, a] > 0
            key[a] = np.int64(values[b, sensor, state, a]) if tried else -_BIG
    else:
        n = np.int64(0)
        for a in range(arms):
            n += np.int64(counts[b, sensor, state, a])
        n = max(n, np.int64(1))
        big_a = (scale * exploration) >> np.int64(16)
        big_b = (big_a * sqrt_q(2 * ln_q(n))) >> np.int64(16)
        for a in range(arms):
            count = np.int64(counts[b, sensor, state, a])
            if count > 0:
                bonus = (big_b * _inv_sqrt_q(count)) >> np.int64(16)
                key[a] = bonus + np.int64(values[b, sensor, state, a])
            else:
                key[a] = _BIG
    top = key[0]
    for a in range(1, arms):
        top = max(top, key[a])
    best, rank = 0, arms
    for a in range(arms):
        if key[a] == top:
            r = (a - offset) % arms
            if r < rank:
                best, rank = a, r
    return best


@njit(cache=True, inline="always")
def _decide(b, m, learning, block, qp, council, tables, out, work):
    """Decision steps 1-4 of row b: r1, r2, the blocked learners' votes, the council's F and
    its sample; the votes go to `work`, the distribution F / T to row m of `out`."""
    values, counts, scale = tables[0], tables[1], tables[2]
    pcg_state, pcg_inc = tables[8], tables[9]
    d_sensor, d_dist = out[2], out[5]
    votes, key, fused = work
    r1, r2 = draw2(pcg_state, pcg_inc, b)  # every decision draws both (Random numbers)
    sc = np.int64(scale[b])
    for i in range(SENSORS):
        votes[i] = 0 if qp[Q_CLEAR_VOTE] == CLEAR_HEADING else i  # heading 0, or its sector
        if block[i]:
            offset = (r1 >> np.int64(3 * i)) & 7
            state = d_sensor[m, i]
            e = qp[Q_EXPLORATION]
            votes[i] = _choose(values, counts, b, i, state, offset, not learning, sc, e, key)
    total = np.int64(0)
    for a in range(SENSORS):  # F_a = sum over l of W[dist(vote_l, a)]
        f = np.int64(0)
        for i in range(SENSORS):
            f += council[votes[i], a]
        fused[a] = f
        total += f
    u = (r2 * total) >> np.int64(32)
    action, cdf = 0, np.int64(0)
    for a in range(SENSORS):  # the smallest a with F_0 + ... + F_a > u
        cdf += fused[a]
        if cdf <= u:
            action += 1
        d_dist[m, a] = np.float64(fused[a]) / np.float64(total)
    return action


@njit(cache=True, inline="always")
def _reward_rate(qp, c_ticks, p_ticks, n):
    """The stage's reward rate x, Q16.16 (Update step 2; `learner.reward_rate`)."""
    c = c_ticks * qp[Q_DT_MS]
    p = p_ticks * qp[Q_DT_MS]
    tau = c + p
    kind = qp[Q_REWARD]
    if kind == REWARD_DELTA:
        alpha, beta = qp[Q_ALPHA], qp[Q_BETA]
        big_u = (beta * p - (alpha + (n - 1) * (alpha + beta)) * c) >> np.int64(16)
        return _tdiv(big_u << np.int64(16), tau)
    if kind == REWARD_OMEGA:
        return _tdiv((p - c) << np.int64(16), tau)
    return -((c << np.int64(16)) // tau)  # ei: c >= 0, tau > 0


@njit(cache=True, inline="always")
def _learn(b, prev, x, qp, tables):
    """Update steps 3-4 of robot b: fold x into each learner's arm, then the bonus scale
    (`FixedCTUCB1.update`, `_update_scale`)."""
    values, counts, scale, rate_min, rate_max, stat_n, stat_mean, stat_m2 = tables[:8]
    rate = qp[Q_RATE]
    for sensor in range(SENSORS):
        state = prev[sensor]
        arm = prev[k._ACTION] if qp[Q_CREDIT] == CREDIT_EXECUTED else prev[SENSORS + sensor]
        old = np.int64(values[b, sensor, state, arm])
        pulls = counts[b, sensor, state, arm]
        values[b, sensor, state, arm] = x if pulls == 0 else old + ((rate * (x - old)) >> 16)
        if pulls < 65535:  # saturating uint16 count
            counts[b, sensor, state, arm] = pulls + 1
    if qp[Q_BONUS_SCALE] == BONUS_RANGE:  # the spread of the rates seen (int64 before stores)
        low = min(np.int64(rate_min[b]), x)
        high = max(np.int64(rate_max[b]), x)
        rate_min[b], rate_max[b] = low, high
        spread = high - low
        scale[b] = spread if spread > 0 else _ONE
        return
    n = np.int64(stat_n[b]) + 1  # uint32 in the table
    mean = np.int64(stat_mean[b])
    d = x - mean
    mean = mean + _tdiv(d, n)
    m2 = stat_m2[b] + ((d * (x - mean)) >> np.int64(16))
    stat_n[b], stat_mean[b], stat_m2[b] = n, mean, m2
    sd = sqrt_q(m2 // n)  # m2 >= 0, n > 0
    scale[b] = 2 * sd if sd > 0 else _ONE


@njit(cache=True)
def _stage(b, m, tick, learning, block, heading, fp, ip, qp, council, book, tables, out, work):
    """Close, learn, decide and begin the stage of row b (RobotBatch._begin_stages with
    `FixedModular`); returns the action's heading, rad."""
    valid, _, c_ticks, length, full, n = k._close(b, m, tick, block, heading, fp, ip, book, out)
    previous = book[3]
    if valid and learning:
        x = _reward_rate(qp, c_ticks, length - c_ticks, previous[b, k._N])
        _learn(b, previous[b], x, qp, tables)
    action = _decide(b, m, learning, block, qp, council, tables, out, work)
    k._begin(b, m, tick, full, n, action, 1, work[0], book, out)
    return action * STEP


@njit(cache=True)
def fixed_tick(
    tick,  # int, this observation's tick
    learning,  # bool
    ranges,  # (B, 8) float32, m
    kinds,  # (B, 8) uint8
    neighbour_heading,  # (B, 8) float64, rad (NaN where no robot)
    pose,  # (B, 3) float64: x, y m, theta rad
    carrying,  # (B,) bool
    u,  # (B, 6) this tick's uniforms (the stage uses none: it draws from PCG32)
    radius,  # float32 collision radius, m
    fp,  # (15,) float64 parameters, kernels.F_*
    ip,  # (11,) int64 parameters, kernels.I_*
    centres,  # (K, 2) bases' centres, m
    qp,  # (9,) int64 fixed-point parameters, Q_*
    council,  # (8, 8) int64: W[dist(d, a)], `learner.council_rows`
    foraging,  # (started (1,), target (B,), avoiding (B,), avoid_end (B,), hold_end (B,))
    book,  # StageBook's (stage, stage_start, clear_tick, previous (B, 20), totals (B, 4))
    tables,  # FixedCTUCB1's (values, counts, scale, rate_min, rate_max, stat_n, stat_mean,
    # stat_m2, pcg_state, pcg_inc); the other bonus scale's statistics (1,), never read
    command,  # out: (linear (B,) m/s, angular (B,) rad/s, led (B,) uint8)
    out,  # out: the decisions' 12 arrays (B, ...), rows m filled in order
):
    """One tick of B robots of the fixed-point modular method in place; returns M, the
    stages begun (`kernels.modular_tick`'s order)."""
    started, target, avoiding, avoid_end, hold_end = foraging
    k._start(pose, target, started)
    block = np.empty(SENSORS, np.bool_)
    wall = np.empty(SENSORS, np.bool_)
    heading = np.empty(SENSORS)
    work = (np.empty(SENSORS, np.int64), np.empty(SENSORS, np.int64), np.empty(SENSORS, np.int64))
    clear_tick = book[2]
    m = 0
    for b in range(pose.shape[0]):
        theta = pose[b, 2]
        starts = k._sense(
            b, tick, ranges, kinds, radius, ip, avoiding, avoid_end, clear_tick, block, wall
        )
        if starts:
            for i in range(SENSORS):
                # the sensed robot's heading at float32 precision, NaN where not blocked
                h = np.float64(np.float32(neighbour_heading[b, i]))
                heading[i] = h if block[i] else np.nan
            turn = _stage(
                b, m, tick, learning, block, heading, fp, ip, qp, council, book, tables, out, work
            )
            m += 1
            avoiding[b] = True
            avoid_end[b] = tick + ip[k.I_ACTION_TICKS]
            hold_end[b] = tick
            target[b] = k._wrap(theta + turn)
        homing = carrying[b] and not avoiding[b] and tick >= hold_end[b]
        home = k._home(pose[b, 0], pose[b, 1], centres) if homing else 0.0
        k._steer_control(b, tick, theta, carrying[b], u[b], wall, home, fp, ip, foraging, command)
    return m


def parameters(settings: Settings, dt_ms: int) -> np.ndarray:
    """The kernel's integer parameters `qp` (Q_*) from the quantised configuration and the
    world's tick in whole ms (`FixedModular.dt_ms`)."""
    s = settings
    values = (s.rate_q, s.exploration_q, s.alpha_q, s.beta_q)
    return np.array((*values, *s.codes(), dt_ms), dtype=np.int64)


def warm_up() -> None:
    """Compile `fixed_tick` (or load it from the cache) for the types a batch passes."""
    b = 2
    i4, i8, u8 = np.int32, np.int64, np.uint64
    foraging = (
        np.zeros(1, bool),
        np.zeros(b),
        np.zeros(b, bool),
        np.zeros(b, i8),
        np.zeros(b, i8),
    )
    book = (
        np.zeros(b, i8),
        np.zeros(b, i8),
        np.zeros(b, i8),
        np.zeros((b, 20), i8),
        np.zeros((b, 4)),
    )
    table = (b, 8, 2, 8)
    tables = (
        np.zeros(table, i4),
        np.zeros(table, np.uint16),
        np.full(b, ONE, i4),
        np.zeros(b, i4),
        np.zeros(b, i4),
        np.zeros(b, np.uint32),
        np.zeros(b, i4),
        np.zeros(b, i8),
        np.ones(b, u8),
        np.ones(b, u8),
    )
    fixed_tick(
        0,
        True,
        np.full((b, 8), np.inf, dtype=np.float32),
        np.zeros((b, 8), dtype=np.uint8),
        np.zeros((b, 8)),
        np.zeros((b, 3)),
        np.zeros(b, dtype=bool),
        np.zeros((b, 6)),
        np.float32(0.04),
        np.ones(15),
        np.zeros(11, dtype=i8),
        np.zeros((1, 2)),
        np.ones(QP_SIZE, dtype=i8),
        np.ones((8, 8), dtype=i8),
        foraging,
        book,
        tables,
        (np.zeros(b), np.zeros(b), np.zeros(b, np.uint8)),
        k.decision_buffers(b),
    )
