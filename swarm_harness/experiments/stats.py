"""The statistical tests behind the claims' verdicts and the learned-vs-fresh intervals.

All tests compare the per-seed values of two groups of runs (scipy.stats):

- "A ahead of B": one-sided Welch t-test (unequal variances),
  H1: mean(A) - mean(B) > 0;
- "A about the same as B": equivalence by TOST (two one-sided Welch tests)
  with a margin of `MARGIN` (15 %) of a reference mean: H1: |mean(A) - mean(B)|
  < margin; its p-value is the larger of the two one-sided p-values;
- "A differs from B by more than the margin" (what contradicts sameness):
  the smaller of the two one-sided Welch tests beyond the margin, doubled
  (Bonferroni over the two directions).

P-values of one claim are Holm-corrected over its points (`holm`) and read
at `ALPHA`. Groups of fewer than two values give NaN (no test); two groups
without variance give 0 or 1 by the sign of the difference.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import stats

__all__ = ["ALPHA", "MARGIN", "beyond", "greater", "holm", "paired_interval", "tost"]

ALPHA = 0.05
"""Family-wise significance level of each claim (after Holm's correction)."""
MARGIN = 0.15
"""Equivalence margin of "about the same", as a fraction of the reference mean."""


def greater(a: Sequence[float], b: Sequence[float], shift: float = 0.0) -> float:
    """P-value of the one-sided Welch t-test H1: mean(a) - mean(b) > shift."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.size < 2 or y.size < 2:
        return math.nan
    if x.var() == 0.0 and y.var() == 0.0:
        return 0.0 if x.mean() - y.mean() > shift else 1.0
    result = stats.ttest_ind(x - shift, y, equal_var=False, alternative="greater")
    return float(result.pvalue)


def tost(a: Sequence[float], b: Sequence[float], margin: float) -> float:
    """P-value of equivalence, H1: |mean(a) - mean(b)| < margin (two one-sided Welch tests)."""
    return max(greater(a, b, -margin), greater(b, a, -margin))


def beyond(a: Sequence[float], b: Sequence[float], margin: float) -> float:
    """P-value of H1: |mean(a) - mean(b)| > margin (both one-sided tests, Bonferroni)."""
    return min(1.0, 2.0 * min(greater(a, b, margin), greater(b, a, margin)))


def holm(pvalues: Sequence[float]) -> list[float]:
    """Holm's step-down adjusted p-values, in the given order; NaN entries stay NaN and
    do not count among the comparisons."""
    order = sorted((p, i) for i, p in enumerate(pvalues) if not math.isnan(p))
    adjusted = [math.nan] * len(pvalues)
    running = 0.0
    for rank, (p, index) in enumerate(order):
        running = max(running, min(1.0, (len(order) - rank) * p))
        adjusted[index] = running
    return adjusted


def paired_interval(
    differences: Sequence[float], level: float = 0.95
) -> tuple[float, float, float]:
    """(mean, low, high): the paired t confidence interval of the mean difference.

    NaN bounds with fewer than two differences."""
    d = np.asarray(differences, dtype=float)
    mean = float(d.mean()) if d.size else math.nan
    if d.size < 2:
        return mean, math.nan, math.nan
    half = float(stats.t.ppf(0.5 + level / 2.0, d.size - 1) * d.std(ddof=1) / math.sqrt(d.size))
    return mean, mean - half, mean + half
