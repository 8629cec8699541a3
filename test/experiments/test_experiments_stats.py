"""The named tests behind the verdicts, against values worked out by hand."""

from __future__ import annotations

import math

import pytest
from scipy import stats as scipy_stats

from swarm_harness.experiments.stats import beyond, greater, holm, paired_interval, tost
from swarm_harness.experiments.verdicts import Check, judge


def test_greater_is_the_one_sided_welch_test() -> None:
    a, b = [10.0, 12.0, 11.0, 13.0], [9.0, 9.5, 10.0, 8.0]
    expected = scipy_stats.ttest_ind(a, b, equal_var=False).pvalue / 2.0
    assert greater(a, b) == pytest.approx(expected)
    assert greater(b, a) == pytest.approx(1.0 - expected)
    assert math.isnan(greater([1.0], b))  # one value: no test
    assert greater([2.0, 2.0], [1.0, 1.0]) == 0.0 and greater([1.0, 1.0], [2.0, 2.0]) == 1.0


def test_tost_and_its_opposite() -> None:
    a, b = [100.0, 101.0, 99.0, 100.5], [101.0, 100.0, 102.0, 99.5]
    assert tost(a, b, 15.0) < 0.001 and beyond(a, b, 15.0) > 0.5
    far = [150.0, 151.0, 149.0, 150.5]
    assert tost(far, b, 15.0) > 0.5 and beyond(far, b, 15.0) < 0.001


def test_holm() -> None:
    assert holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    adjusted = holm([0.02, math.nan])
    assert adjusted[0] == 0.02 and math.isnan(adjusted[1])


def test_paired_interval() -> None:
    mean, _, high = paired_interval([6.0, 4.0, 6.0])
    half = scipy_stats.t.ppf(0.975, 2) * scipy_stats.tstd([6.0, 4.0, 6.0]) / math.sqrt(3)
    assert mean == pytest.approx(16 / 3) and high - mean == pytest.approx(half)
    assert math.isnan(paired_interval([1.0])[1])


@pytest.mark.parametrize(
    ("p_for", "p_against", "verdict"),
    [
        ([0.001, 0.002], [0.9, 0.9], "agrees"),
        ([0.001, 0.5], [0.9, 0.5], "partly"),
        ([0.5, 0.9], [0.001, 0.5], "disagrees"),
        ([0.2, 0.3], [0.4, 0.5], "inconclusive"),
        ([0.001, 0.03, 0.9], [0.9, 0.9, 0.9], "partly"),  # 0.03 x 2 = 0.06 after Holm
        ([0.03, 0.001], [0.9, 0.9], "agrees"),  # Holm: 0.001 x 2, then 0.03 x 1
    ],
)
def test_judge(p_for: list[float], p_against: list[float], verdict: str) -> None:
    checks = [Check(str(i), f, a) for i, (f, a) in enumerate(zip(p_for, p_against, strict=True))]
    assert judge(checks)[0] == verdict
    assert judge([])[0] == "not run"


def test_wilcoxon_share_and_spearman() -> None:
    from swarm_harness.experiments.stats import share_interval, spearman, wilcoxon_greater

    assert wilcoxon_greater([1, 2, 3, 4, 5]) == 1 / 32  # exact: all 32 sign patterns
    assert wilcoxon_greater([0, 0, 0]) == 1.0 and math.isnan(wilcoxon_greater([1]))
    share, low, high = share_interval([5, 6, 7], [1, 2, 3], [9, 10, 11])
    assert share == 0.5 and math.isclose(low, 0.5) and math.isclose(high, 0.5)
    rho, p = spearman([1, 2, 3, 4, 5, 6], [2, 1, 4, 3, 6, 5])
    assert math.isclose(rho, 29 / 35) and math.isclose(p, 42 / 720)  # exact permutation
    assert math.isnan(spearman([1, 1, 1], [1, 2, 3])[0])
