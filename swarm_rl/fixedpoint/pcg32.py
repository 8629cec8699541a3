"""PCG32 (O'Neill's pcg32_random_r, XSH-RR 64/32), vectorised over robots.

Each robot's fixed-point learner has its own generator; uint64 numpy
arithmetic wraps modulo 2^64 as C's does, so a row's outputs are those of
the C reference for its (state, inc). docs/model.md, "Random numbers".
"""

from __future__ import annotations

import numpy as np

MULTIPLIER = np.uint64(6364136223846793005)
SEED_KEY = 2
"""Spawn key of the learner's stream: the world's is 0, the robot stream's 1."""


def seed_pair(seed: int, robot: int) -> tuple[int, int]:
    """(initstate, initseq) of robot `robot` in a world of root seed `seed`."""
    sequence = np.random.SeedSequence(int(seed), spawn_key=(SEED_KEY, int(robot)))
    initstate, initseq = sequence.generate_state(2, np.uint64)
    return int(initstate), int(initseq)


def srandom(initstate: np.ndarray, initseq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """pcg32_srandom_r for arrays (M,) of uint64: the (state, inc) arrays it leaves."""
    initstate = np.asarray(initstate, dtype=np.uint64).reshape(-1)
    inc = (np.asarray(initseq, dtype=np.uint64).reshape(-1) << np.uint64(1)) | np.uint64(1)
    state = np.zeros_like(inc)
    state = state * MULTIPLIER + inc
    state = state + initstate
    state = state * MULTIPLIER + inc
    return state, inc


def output(old: np.ndarray) -> np.ndarray:
    """The 32-bit outputs (uint32) of states `old` (uint64 arrays): XSH-RR."""
    shifted = (((old >> np.uint64(18)) ^ old) >> np.uint64(27)).astype(np.uint32)  # mod 2^32
    rot = (old >> np.uint64(59)).astype(np.uint32)
    return (shifted >> rot) | (shifted << ((np.uint32(32) - rot) & np.uint32(31)))


def draw(state: np.ndarray, inc: np.ndarray, rows: np.ndarray, count: int) -> np.ndarray:
    """`count` successive outputs (M, count) int64 of the generators of `rows` (M,).

    `state` (B,) is advanced in place; `inc` (B,) is the generators' increments.
    """
    add = inc[rows]
    olds = np.empty((len(rows), count), dtype=np.uint64)
    olds[:, 0] = state[rows]
    for k in range(1, count):
        olds[:, k] = olds[:, k - 1] * MULTIPLIER + add
    state[rows] = olds[:, -1] * MULTIPLIER + add
    return output(olds).astype(np.int64)  # all outputs in one pass
