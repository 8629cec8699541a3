"""Q16.16 arithmetic of the fixed-point learner: tables, ln, 1/sqrt, isqrt, sqrt, tdiv.

The rules are docs/model.md's, section "The fixed-point modular learner":
every function here is exact integer arithmetic over numpy int64/uint64
arrays (or Python ints, for the scalar reference), so the results do not
depend on the CPU. The tables are computed once with `swarm_contracts.fmath`
(exact IEEE operations) and rounded half to even (`np.rint`); floats appear
only there and in `quantise`, never in the learner's arithmetic.
"""

from __future__ import annotations

import numpy as np

from swarm_contracts import fmath

from ..encodings import SIGMA_DEG, SIGMA_UNIT

ONE = 1 << 16
"""1.0 in Q16.16."""
LN_BITS = 8
"""Mantissa bits of the ln table: LN[i] = ln(1 + i / 256)."""

LN = np.rint(ONE * fmath.log(1.0 + np.arange(1 << LN_BITS) / 256.0)).astype(np.int64)
"""LN[i] = rint(65536 ln(1 + i/256)), i = 0..255 (uint16 values)."""
LN2_Q = int(np.rint(ONE * fmath.log(2.0)))
"""rint(65536 ln 2) = 45426."""
INV_SQRT = np.concatenate(
    ([0], np.rint(ONE / np.sqrt(np.arange(1.0, 256.0))).astype(np.int64))
).astype(np.int64)
"""INV_SQRT[n] = rint(65536 / sqrt(n)), n = 1..255; INV_SQRT[0] = 0 (uint32 values)."""
# np.sqrt and / are correctly rounded IEEE operations: the table is the same everywhere

INT32_MIN, INT32_MAX = -(1 << 31), (1 << 31) - 1
COUNT_MAX = 65535
"""Counts are uint16 and saturate here."""


def quantise(x: float) -> int:
    """A float setting in Q16.16: round half to even of x * 65536 (done once, on the host)."""
    return int(np.rint(np.float64(x) * ONE))


def kernel_q(sigma: float, unit: str) -> np.ndarray:
    """The council kernel W (5,) int64: W[d] = rint(65536 exp(-(x / sigma)^2 / 2)).

    d = 0..4 is the circular distance in 45-degree steps; x = 45 d (unit deg) or d (step).
    """
    if unit not in ("deg", "step"):
        raise ValueError(f"council sigma_unit must be 'deg' or 'step', got {unit!r}")
    if not sigma > 0:
        raise ValueError(f"council sigma must be positive, got {sigma!r}")
    x = np.arange(5, dtype=np.float64) * (45.0 if SIGMA_UNIT.code(unit) == SIGMA_DEG else 1.0)
    return np.rint(ONE * fmath.exp(-((x / sigma) ** 2) / 2.0)).astype(np.int64)


def floor_log2(n: np.ndarray) -> np.ndarray:
    """floor(log2 n) of integers 1 <= n < 2^53 (frexp is exact for them)."""
    return np.frexp(np.asarray(n, dtype=np.float64))[1].astype(np.int64) - 1


def ln_q(n: np.ndarray) -> np.ndarray:
    """ln n in Q16.16 for integers n >= 1 (uint32 range), int64.

    k = floor(log2 n); the 8 bits after the leading one index LN (the mantissa
    shifted up when k <= 8, truncated when k > 8).
    """
    n = np.asarray(n, dtype=np.int64)
    k = floor_log2(n)
    up = n << np.maximum(LN_BITS - k, 0)
    down = n >> np.maximum(k - LN_BITS, 0)
    i = np.where(k <= LN_BITS, up, down) - 256
    return k * LN2_Q + LN[i]


def inv_sqrt_q(n: np.ndarray) -> np.ndarray:
    """1 / sqrt(n) in Q16.16 for 1 <= n <= 65535, int64.

    INV_SQRT[n] for n < 256; else with j >= 1 the smallest such that
    n >> 2j < 256: INV_SQRT[n >> 2j] >> j. (j = max(0, (k - 6) // 2), k = floor(log2 n).)
    """
    n = np.asarray(n, dtype=np.int64)
    j = np.maximum((floor_log2(n) - 6) // 2, 0)
    return INV_SQRT[n >> (2 * j)] >> j


def isqrt(x: np.ndarray) -> np.ndarray:
    """floor(sqrt(x)), exact, for unsigned 64-bit integers x (uint64 or non-negative int64).

    float64's sqrt is correctly rounded, so its floor is within 1 of the
    answer; one integer correction each way makes it exact on any CPU.
    Returns uint64.
    """
    x = np.asarray(x)
    if x.dtype == np.int64 and x.size and x.max() < (1 << 62):
        return _isqrt_int64(x).astype(np.uint64)
    x = x.astype(np.uint64)
    top = np.uint64(0xFFFFFFFF)
    r = np.minimum(np.floor(np.sqrt(x.astype(np.float64))), 4294967295.0).astype(np.uint64)
    r = np.where(r * r > x, r - np.uint64(1), r)  # r <= 2^32 - 1: r * r does not wrap
    up = r + np.uint64(1)
    return np.where((r < top) & (up * up <= x), up, r)


def _isqrt_int64(x: np.ndarray) -> np.ndarray:
    """isqrt of int64 0 <= x < 2^62 in int64 (r <= 2^31: (r + 1)^2 does not overflow)."""
    r = np.sqrt(x.astype(np.float64)).astype(np.int64)  # non-negative: truncation is floor
    r -= r * r > x
    r += (r + 1) * (r + 1) <= x
    return r


def sqrt_q(x: np.ndarray) -> np.ndarray:
    """The Q16.16 square root of Q16.16 x >= 0: isqrt(x << 16), int64."""
    x = np.asarray(x, dtype=np.int64)
    top = x.max(initial=0)
    if top < (1 << 36):
        # x * 65536 < 2^52 is exact in float64, and below 2^52 the floor of the
        # correctly rounded sqrt is the integer square root (no correction needed)
        return np.sqrt(x * 65536.0).astype(np.int64)
    if top < (1 << 46):
        return _isqrt_int64(x << 16)
    return isqrt(x.astype(np.uint64) << np.uint64(16)).astype(np.int64)


def tdiv(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Integer division truncating toward zero (C99 `/`), int64 (numpy's // floors)."""
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    q = np.abs(a) // np.abs(b)
    return np.where((a < 0) != (b < 0), -q, q)


def tdiv_positive(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """`tdiv` for divisors b > 0 (durations, counts), cheaper: ceil for a < 0, floor else."""
    return (a + (a < 0) * (b - 1)) // b
