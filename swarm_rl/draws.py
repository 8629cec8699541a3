"""The robots' uniform draws compiled (numba): numpy's SeedSequence, PCG64 and random.

`RobotStreams` fills a block of ``BLOCK_TICKS x PER_TICK`` uniforms per robot
every 256 ticks from ``np.random.default_rng(SeedSequence(s, spawn_key=(1, i,
block))).random(...)``. Building a SeedSequence and a PCG64 costs about 30 us
per robot in numpy, 20 times the drawing itself; `fill` does the same work for
every robot in one loop: SeedSequence's entropy assembly and pool mixing
(32-bit hash arithmetic), its ``generate_state(4, uint64)``, PCG64's seeding
(``pcg_setseq_128_srandom_r``), the XSL-RR 128-bit generator and the doubles
``(x >> 11) * 2**-53``, the same integers and so the same bits
(`test/robot/test_robot_core_paths.py` compares them with numpy's).

Integers only (and one exact multiplication by a power of two): no result
depends on the CPU.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["entropy_words", "fill"]

_M32 = np.uint64(0xFFFFFFFF)
# numpy/random/bit_generator.pyx
_INIT_A, _MULT_A = np.uint64(0x43B0D7E5), np.uint64(0x931E8875)
_INIT_B, _MULT_B = np.uint64(0x8B51F9DD), np.uint64(0x58F38DED)
_MIX_L, _MIX_R = np.uint64(0xCA01F9DD), np.uint64(0x4973F715)
_POOL = 4
# PCG_DEFAULT_MULTIPLIER_128 (numpy/random/src/pcg64/pcg64.h), high and low words
_MUL_HI, _MUL_LO = np.uint64(2549297995355413924), np.uint64(4865540595714422341)
_U0, _U1, _U11, _U16, _U32, _U58, _U63 = (np.uint64(v) for v in (0, 1, 11, 16, 32, 58, 63))
_TO_DOUBLE = 1.0 / 9007199254740992.0  # 2**-53


def _words(n: int) -> list[int]:
    """numpy's `_int_to_uint32_array`: n's 32-bit words, least significant first."""
    if n == 0:
        return [0]
    words = []
    while n > 0:
        words.append(n & 0xFFFFFFFF)
        n >>= 32
    return words


def entropy_words(keys: list[np.random.SeedSequence]) -> tuple[np.ndarray, np.ndarray] | None:
    """Each key's assembled entropy with room for one more spawn word (the block).

    Returns (words (B, E) uint64, lengths (B,) without the block word), or None when a
    key's entropy is not a plain non-negative int (then numpy fills the blocks).
    """
    rows = []
    for key in keys:
        if not isinstance(key.entropy, int) or key.entropy < 0:
            return None
        run = _words(key.entropy)
        spawn = [w for v in key.spawn_key for w in _words(int(v))]
        run += [0] * (_POOL - len(run))  # the child always has a spawn key: padded
        rows.append(run + spawn)
    width = max(len(r) for r in rows) + 1
    words = np.zeros((len(rows), width), dtype=np.uint64)
    for b, row in enumerate(rows):
        words[b, : len(row)] = row
    return words, np.array([len(r) for r in rows], dtype=np.int64)


@njit(cache=True, inline="always")
def _mul(a, b):
    """The 128-bit product of two uint64, (high, low)."""
    a_lo, a_hi, b_lo, b_hi = a & _M32, a >> _U32, b & _M32, b >> _U32
    p0, p1, p2, p3 = a_lo * b_lo, a_lo * b_hi, a_hi * b_lo, a_hi * b_hi
    mid = (p0 >> _U32) + (p1 & _M32) + (p2 & _M32)
    return p3 + (p1 >> _U32) + (p2 >> _U32) + (mid >> _U32), (p0 & _M32) | (mid << _U32)


@njit(cache=True, inline="always")
def _step(s_hi, s_lo, i_hi, i_lo):
    """PCG's LCG step, state * multiplier + increment (mod 2**128)."""
    hi, lo = _mul(s_lo, _MUL_LO)
    hi = hi + s_lo * _MUL_HI + s_hi * _MUL_LO
    low = lo + i_lo
    return hi + i_hi + (_U1 if low < lo else _U0), low


@njit(cache=True, inline="always")
def _hashmix(value, h):
    """SeedSequence's hashmix: the mixed value and the next hash constant."""
    value = value ^ h
    h = (h * _MULT_A) & _M32
    value = (value * h) & _M32
    return value ^ (value >> _U16), h


@njit(cache=True, inline="always")
def _mix(x, y):
    r = ((_MIX_L * x) - (_MIX_R * y)) & _M32
    return r ^ (r >> _U16)


@njit(cache=True)
def _seed(entropy, n, pool, state32):
    """PCG64's (state, increment) words seeded from the SeedSequence of `entropy`[:n]."""
    h = _INIT_A
    for i in range(_POOL):
        pool[i], h = _hashmix(entropy[i] if i < n else _U0, h)
    for src in range(_POOL):
        for dst in range(_POOL):
            if src != dst:
                v, h = _hashmix(pool[src], h)
                pool[dst] = _mix(pool[dst], v)
    for src in range(_POOL, n):
        for dst in range(_POOL):
            v, h = _hashmix(entropy[src], h)
            pool[dst] = _mix(pool[dst], v)
    h = _INIT_B
    for k in range(8):  # generate_state(4, uint64): 8 words of 32 bits
        v = pool[k % _POOL] ^ h
        h = (h * _MULT_B) & _M32
        v = (v * h) & _M32
        state32[k] = v ^ (v >> _U16)
    w0, w1 = state32[0] | (state32[1] << _U32), state32[2] | (state32[3] << _U32)
    w2, w3 = state32[4] | (state32[5] << _U32), state32[6] | (state32[7] << _U32)
    # pcg_setseq_128_srandom_r: initstate (w0, w1), initseq (w2, w3)
    i_hi, i_lo = (w2 << _U1) | (w3 >> _U63), (w3 << _U1) | _U1
    s_hi, s_lo = _step(_U0, _U0, i_hi, i_lo)
    low = s_lo + w1
    s_hi, s_lo = _step(s_hi + w0 + (_U1 if low < s_lo else _U0), low, i_hi, i_lo)
    return s_hi, s_lo, i_hi, i_lo


@njit(cache=True)
def fill(entropy, lengths, block, out):
    """Block `block` of every robot's draws into `out` (T, B, K), in numpy's order.

    entropy (B, E) uint64 32-bit words and lengths (B,) from `entropy_words`;
    block < 2**32 (one spawn word).
    """
    pool = np.empty(_POOL, np.uint64)
    state32 = np.empty(8, np.uint64)
    for b in range(entropy.shape[0]):
        n = lengths[b]
        entropy[b, n] = np.uint64(block)
        s_hi, s_lo, i_hi, i_lo = _seed(entropy[b], n + 1, pool, state32)
        for t in range(out.shape[0]):
            for k in range(out.shape[2]):
                s_hi, s_lo = _step(s_hi, s_lo, i_hi, i_lo)
                x = s_hi ^ s_lo  # XSL-RR output
                r = s_hi >> _U58
                x = (x >> r) | (x << ((np.uint64(64) - r) & _U63))
                out[t, b, k] = np.float64(x >> _U11) * _TO_DOUBLE
