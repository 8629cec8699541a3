"""The fixed-point learner's arithmetic (issue 16): exact functions, tables, PCG32, C header."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarm_rl.fixedpoint import arith, header, pcg32, reference


def test_isqrt_is_exact_on_edge_cases_up_to_2_62():
    roots = [0, 1, 2, 3, 255, 256, 65535, 65536, 2**26 + 1, 94906265, 2**31 - 1, 2**31]
    xs = {r * r + d for r in roots for d in (-1, 0, 1) if r * r + d >= 0}
    xs |= {2**k + d for k in range(63) for d in (-1, 0, 1)}
    xs |= {(2**32 - 1) ** 2, (2**32 - 1) ** 2 - 1, 2**64 - 1, 2**63 - 1}
    xs |= set(np.random.default_rng(1).integers(0, 2**62, 20_000).tolist())
    xs = sorted(xs)
    got = arith.isqrt(np.array(xs, dtype=np.uint64))
    assert got.dtype == np.uint64
    assert [int(v) for v in got] == [math.isqrt(x) for x in xs]


def test_the_published_pcg32_demo_values():
    state, inc = pcg32.srandom([42, 42], [54, 54])
    out = pcg32.draw(state, inc, np.array([0, 1]), 6)
    expected = [0xA15C02B7, 0x7B47F409, 0xBA1D3330, 0x83D2F293, 0xBFA4784B, 0xCBED606E]
    assert out.tolist() == [expected, expected]
    scalar = reference.PCG32(42, 54)
    assert [scalar.next() for _ in range(6)] == expected


def test_tables_and_constants_are_the_specs():
    assert arith.LN2_Q == 45426 and arith.LN[0] == 0 and arith.LN[128] == 26573
    assert arith.LN.max() < 2**16 and len(arith.LN) == 256
    assert arith.INV_SQRT[0] == 0 and arith.INV_SQRT[1] == 65536 and arith.INV_SQRT[4] == 32768
    assert arith.kernel_q(2.0, "deg").tolist() == [65536, 0, 0, 0, 0]
    assert arith.kernel_q(2.0, "step").tolist() == [65536, 57835, 39750, 21276, 8869]
    assert arith.quantise(0.1) == 6554 and arith.quantise(0.5 / 65536) == 0  # half to even


def test_ln_and_inv_sqrt_follow_the_rules_and_approximate():
    n = np.arange(1, 70_000)
    ln = arith.ln_q(n)
    assert [int(v) for v in ln[:2000]] == [reference.ln_q(int(k)) for k in n[:2000]]
    assert np.all(np.abs(ln / 65536 - np.log(n)) < 0.01)
    counts = np.arange(1, 65536)
    inv = arith.inv_sqrt_q(counts)
    assert [int(v) for v in inv[::97]] == [reference.inv_sqrt_q(int(k)) for k in counts[::97]]
    assert np.all(np.abs(inv / 65536 - 1 / np.sqrt(counts)) < 0.01)
    assert int(arith.inv_sqrt_q(np.array([256]))[0]) == arith.INV_SQRT[64] >> 1


def test_tdiv_truncates_toward_zero():
    a = np.array([7, -7, 7, -7, 0, -1])
    b = np.array([2, 2, -2, -2, 3, 65536])
    assert arith.tdiv(a, b).tolist() == [3, -3, -3, 3, 0, 0]
    assert [reference.tdiv(int(x), int(y)) for x, y in zip(a, b, strict=True)] == [
        3,
        -3,
        -3,
        3,
        0,
        0,
    ]


def test_sqrt_q():
    x = np.array([0, 65536, 4 * 65536, 2 * 65536, 1])
    assert arith.sqrt_q(x).tolist() == [0, 65536, 131072, 92681, 256]


def test_the_committed_header_is_a_fresh_generation():
    assert header.DEFAULT_PATH.read_text() == header.generate()
    text = header.generate()
    for name in ("SL_LN", "SL_INV_SQRT", "SL_W_DEG_SIGMA2", "SL_W_STEP_SIGMA2", "SL_LN2_Q 45426"):
        assert name in text
    assert "#include <stdint.h>" in text and "#ifndef SWARM_TABLES_H" in text
    assert header.CODES_PATH.read_text() == header.generate_codes()


@pytest.mark.parametrize("dt", [0.1005, 0.00025])
def test_a_tick_of_no_whole_ms_is_refused(dt):
    from swarm_rl.fixedpoint.modular import whole_ms

    with pytest.raises(ValueError, match="whole number of ms"):
        whole_ms(dt)
    assert whole_ms(0.1) == 100 and whole_ms(0.05) == 50


def test_isqrt_int64_path_equals_the_uint64_path():
    x = np.random.default_rng(2).integers(0, 2**62, 50_000)
    edges = [r * r + d for r in (2**31 - 1, 2**31, 3037000499) for d in (-1, 0, 1)]
    x = np.concatenate([x, [v for v in edges if v < 2**62]])
    assert [int(v) for v in arith.isqrt(x)] == [math.isqrt(int(v)) for v in x]
    q = np.random.default_rng(3).integers(0, 2**46, 20_000)
    assert [int(v) for v in arith.sqrt_q(q)] == [math.isqrt(int(v) << 16) for v in q]


def test_tdiv_positive_is_tdiv_for_positive_divisors():
    rng = np.random.default_rng(4)
    a = np.concatenate([rng.integers(-(2**40), 2**40, 20_000), [-7, -6, -1, 0, 1, 6, 7]])
    b = np.concatenate([rng.integers(1, 2**20, 20_000), [2, 3, 7, 5, 7, 3, 7]])
    assert np.array_equal(arith.tdiv_positive(a, b), arith.tdiv(a, b))
    assert arith.tdiv_positive(np.array([-7, 7]), np.array([2, 2])).tolist() == [-3, 3]


def test_sqrt_q_below_2_36_by_float_alone_is_exact():
    # below 2^52, floor(sqrt(y)) in float64 is exact: check every square boundary's
    # neighbours near the top, where the margin is thinnest, and random values
    k = np.arange(2**26 - 3000, 2**26, dtype=np.int64)
    y = np.concatenate([k * k - 1, k * k, k * k + 1])
    assert np.array_equal(
        np.sqrt(y.astype(np.float64)).astype(np.int64), [math.isqrt(int(v)) for v in y]
    )
    x = y >> 16  # sqrt_q's inputs whose x << 16 lies just below or at k^2
    x = np.concatenate([x, np.random.default_rng(6).integers(0, 2**36, 50_000), [0, 1, 2**36 - 1]])
    assert [int(v) for v in arith.sqrt_q(x)] == [math.isqrt(int(v) << 16) for v in x]
    k = np.arange(1, 2**26, 997, dtype=np.int64)
    y = np.concatenate([k * k - 1, k * k])
    assert np.array_equal(
        np.sqrt(y.astype(np.float64)).astype(np.int64), [math.isqrt(int(v)) for v in y]
    )
