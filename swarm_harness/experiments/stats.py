"""The statistical tests behind the claims' verdicts and the learned-vs-fresh intervals.

All tests compare the per-seed values of two groups of runs (scipy.stats):

- "A ahead of B": one-sided Welch t-test (unequal variances),
  H1: mean(A) - mean(B) > 0;
- "A about the same as B": equivalence by TOST (two one-sided Welch tests)
  with a margin of `MARGIN` (15 %) of a reference mean: H1: |mean(A) - mean(B)|
  < margin; its p-value is the larger of the two one-sided p-values;
- "A differs from B by more than the margin" (what contradicts sameness):
  the smaller of the two one-sided Welch tests beyond the margin, doubled
  (Bonferroni over the two directions);
- "learned tables beat fresh ones" (the arms of one seed paired): the
  one-sided Wilcoxon signed-rank test on the per-seed differences
  (`wilcoxon_greater`), with learning's share of the fresh-to-oracle gap and
  its paired bootstrap interval (`share_interval`);
- reward against deliveries: Spearman's rank correlation with an exact
  permutation p-value up to 8 pairs (`spearman`).

P-values of one claim are Holm-corrected over its points (`holm`) and read
at `ALPHA`. Groups of fewer than two values give NaN (no test); two groups
without variance give 0 or 1 by the sign of the difference.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from itertools import permutations

import numpy as np
from scipy import stats

__all__ = [
    "ALPHA",
    "MARGIN",
    "beyond",
    "greater",
    "holm",
    "paired_interval",
    "share_interval",
    "spearman",
    "tost",
    "wilcoxon_greater",
]

BOOTSTRAP = 10_000
"""Resamples of the paired bootstrap (`share_interval`)."""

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


def wilcoxon_greater(differences: Sequence[float]) -> float:
    """P-value of the one-sided Wilcoxon signed-rank test H1: the differences' median > 0
    (scipy.stats.wilcoxon; exact without ties and zeros, zero differences dropped by
    Wilcoxon's rule). NaN with fewer than two non-zero differences; 1.0 when all are 0."""
    d = np.asarray(differences, dtype=float)
    nonzero = d[d != 0.0]
    if d.size >= 2 and nonzero.size == 0:
        return 1.0
    if nonzero.size < 2:
        return math.nan
    return float(stats.wilcoxon(nonzero, alternative="greater").pvalue)


def _share(learned: np.ndarray, fresh: np.ndarray, oracle: np.ndarray) -> np.ndarray:
    gap = oracle.mean(axis=-1) - fresh.mean(axis=-1)
    gain = learned.mean(axis=-1) - fresh.mean(axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(gap != 0.0, gain / gap, np.nan)


def share_interval(
    learned: Sequence[float],
    fresh: Sequence[float],
    oracle: Sequence[float],
    level: float = 0.95,
    seed: int = 0,
) -> tuple[float, float, float]:
    """(share, low, high): learning's share of the gap, (mean learned - mean fresh) /
    (mean oracle - mean fresh), and its percentile bootstrap interval, the seeds
    resampled with their three arms together (paired). NaN bounds with fewer than two
    seeds; resamples with no gap are left out. All NaN where the oracle's mean is not
    above fresh's (no gap to share)."""
    arms = [np.asarray(a, dtype=float) for a in (learned, fresh, oracle)]
    if not arms[2].mean() > arms[1].mean():
        return math.nan, math.nan, math.nan
    share = float(_share(*arms))
    n = arms[0].size
    if n < 2:
        return share, math.nan, math.nan
    picks = np.random.default_rng(seed).integers(0, n, size=(BOOTSTRAP, n))
    shares = _share(*(a[picks] for a in arms))
    gap = arms[2][picks].mean(axis=1) - arms[1][picks].mean(axis=1)
    shares = shares[np.isfinite(shares) & (gap > 0.0)]
    if shares.size == 0:
        return share, math.nan, math.nan
    low, high = np.quantile(shares, [0.5 - level / 2.0, 0.5 + level / 2.0])
    return share, float(low), float(high)


def spearman(x: Sequence[float], y: Sequence[float]) -> tuple[float, float]:
    """(rho, two-sided p) of Spearman's rank correlation (scipy.stats.spearmanr; average
    ranks for ties). The p-value is exact by permutation up to 8 pairs, else scipy's
    t approximation. NaN with fewer than three pairs or a constant side."""
    a, b = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if a.size < 3 or np.ptp(a) == 0.0 or np.ptp(b) == 0.0:
        return math.nan, math.nan
    result = stats.spearmanr(a, b)
    rho = float(result.statistic)
    if a.size > 8:
        return rho, float(result.pvalue)
    ra, rb = stats.rankdata(a), stats.rankdata(b)
    shuffled = rb[np.array(list(permutations(range(a.size))))]  # (n!, n)
    ca, cb = ra - ra.mean(), shuffled - rb.mean()
    values = (cb @ ca) / np.sqrt((ca @ ca) * np.einsum("ij,ij->i", cb, cb))
    return rho, float(np.mean(np.abs(values) >= abs(rho) - 1e-12))
