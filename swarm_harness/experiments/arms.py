"""What learning adds, per point: the three evaluation arms and reward against deliveries.

Every learning run is evaluated three times from identical copies of the
world and robots at the end of learning (`protocol`): with fresh tables
(what the method's structure gives), with the learned tables (structure
plus learning) and with the oracle's votes (the bound a perfect learner
reaches through the same structure; `oracle`). Per learning line, arena and
robot count this module gives the three means, learned minus fresh with its
paired t interval, the one-sided Wilcoxon signed-rank test of "learned beats
fresh" (the seeds paired), and learning's share of the gap,
(learned - fresh) / (oracle - fresh), with a paired bootstrap interval.

Reward against deliveries: per point, Spearman's rank correlation between
the mean stage reward and the pucks, across the methods (one mean per line)
and within each learning method across its runs' learned and fresh arms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from swarm_harness.experiments.analysis import Point, all_lines, label_of, line_rows, point
from swarm_harness.experiments.schema import Experiment, Reading
from swarm_harness.experiments.stats import (
    ALPHA,
    paired_interval,
    share_interval,
    spearman,
    wilcoxon_greater,
)
from swarm_harness.experiments.store import arm_value
from swarm_harness.experiments.sweep import Line
from swarm_harness.experiments.verdicts import fmt, fmt_p, table

__all__ = [
    "ArmPoint",
    "arm_point",
    "arms_section",
    "method_correlation",
    "methods_correlation",
    "reward_section",
    "share_cell",
]

LEARNED, NO_GAIN, FRESH_AHEAD = "learned > fresh", "no evidence", "fresh > learned"
TOO_FEW = "too few seeds"
"""The verdict where the test cannot reach ALPHA: its smallest p-value, 2^-n, is above it."""


@dataclass(frozen=True)
class ArmPoint:
    """The three arms of one learning line at one point (seeds with a fresh arm)."""

    robots: int
    learned: Point
    fresh: Point
    oracle: Point | None
    """None when the store has no oracle arm (made before it existed)."""
    difference: tuple[float, float, float]
    """Learned - fresh: (mean, low, high), 95 % paired t interval."""
    p_greater: float
    """One-sided Wilcoxon signed-rank p-value of learned > fresh."""
    p_less: float
    """The same of fresh > learned."""
    share: tuple[float, float, float] | None
    """Learning's share of the fresh-to-oracle gap (share, low, high), or None."""

    @property
    def verdict(self) -> str:
        """Whether learned beats fresh by the Wilcoxon test at ALPHA (per point)."""
        if 2.0**-self.learned.n >= ALPHA:
            return TOO_FEW
        if self.p_greater < ALPHA:
            return LEARNED
        return FRESH_AHEAD if self.p_less < ALPHA else NO_GAIN


def arm_point(robots: int, rows: list[dict]) -> ArmPoint | None:
    """The arms of `rows` (one line's runs at one point), or None without a fresh arm."""
    pairs = [r for r in rows if arm_value(r, "fresh") is not None]
    if not pairs:
        return None
    learned = [float(r["pucks"]) for r in pairs]
    fresh = [float(arm_value(r, "fresh")) for r in pairs]
    d = [a - b for a, b in zip(learned, fresh, strict=True)]
    bound = [r for r in pairs if arm_value(r, "oracle") is not None]
    oracle, share = None, None
    if len(bound) == len(pairs):
        values = [float(arm_value(r, "oracle")) for r in pairs]
        oracle = point(robots, values)
        share = share_interval(learned, fresh, values)
    return ArmPoint(
        robots,
        point(robots, learned),
        point(robots, fresh),
        oracle,
        paired_interval(d),
        wilcoxon_greater(d),
        wilcoxon_greater([-x for x in d]),
        share,
    )


def _line_arms(experiment, line, arena, rows, reading) -> list[ArmPoint]:
    found = []
    for n in experiment.sweep.robots:
        arms = arm_point(n, line_rows(experiment, line, arena, n, rows, reading))
        if arms is not None:
            found.append(arms)
    return found


def _interval(values: tuple[float, float, float] | None, form: str) -> str:
    if values is None or math.isnan(values[0]):
        return "–"
    mean, low, high = values
    if math.isnan(low):
        return form.format(mean)
    return f"{form.format(mean)} [{form.format(low)}, {form.format(high)}]"


def share_cell(share: tuple[float, float, float] | None) -> str:
    """Learning's share as "+47 % [+40, +60]" (percent), or "–"."""
    if share is None or math.isnan(share[0]):
        return "–"
    mean, low, high = (100.0 * v for v in share)
    return f"{mean:+.0f} %" + ("" if math.isnan(low) else f" [{low:+.0f}, {high:+.0f}]")


def _arm_row(line: Line, arena: str, arms: ArmPoint) -> list[str]:
    return [
        label_of(line, True, True),
        arena,
        str(arms.robots),
        str(arms.learned.n),
        fmt(arms.fresh),
        fmt(arms.learned),
        fmt(arms.oracle),
        _interval(arms.difference, "{:+.1f}"),
        fmt_p(arms.p_greater),
        share_cell(arms.share),
        arms.verdict,
    ]


ARMS_TEXT = (
    "Each learning run is evaluated three times from identical copies of the world and "
    "robots at the end of learning: *fresh* (untrained tables: what the method's structure "
    "gives), *learned* (the learned tables: structure plus learning) and *oracle* (every "
    "learner that is asked votes what dynamic window would choose: the bound a perfect "
    "learner reaches through the same structure). Pucks in the evaluation, mean ± SE over "
    "seeds; learned - fresh: mean [95 % paired t interval], the arms of a seed paired; "
    '"Wilcoxon p": the one-sided Wilcoxon signed-rank test of learned > fresh on the '
    "per-seed differences (scipy.stats.wilcoxon, exact without ties; per point, not "
    "corrected over points); *learning's share* = (learned - fresh) / (oracle - fresh), "
    "[95 % paired bootstrap percentile interval, seeds resampled with their three arms, "
    '10,000 resamples; resamples without a gap left out; "–" where the oracle does '
    "not deliver more than fresh tables, so there is no gap to share]. A gain is called "
    "learned only where the test finds learned > "
    f"fresh at alpha = {ALPHA:g}; fresh > learned: the same test the other way; *too few "
    "seeds*: with 4 seeds or fewer the test cannot reach alpha (its smallest p is 2^-n)."
)


def arms_section(
    experiment: Experiment,
    rows: dict,
    reading: Reading,
    figures: str,
    tail: str,
    title: str | None = None,
) -> list[str]:
    """Fresh, learned and oracle per learning line, arena and robot count, with the figure."""
    body = []
    for line in (line for line in all_lines(experiment) if line.learns):
        for arena in experiment.sweep.arenas:
            body += [
                _arm_row(line, arena, a)
                for a in _line_arms(experiment, line, arena, rows, reading)
            ]
    out = [f"### Structure, learning and the bound ({title or reading.title})", "", ARMS_TEXT, ""]
    if not body:
        return [*out, "No fresh-table evaluations in these results.", ""]
    if all(cells[6] == "–" for cells in body):
        out += [
            "**This store predates the oracle arm** (its rows have no oracle columns): the "
            "oracle and learning's share are not measured here.",
            "",
        ]
    header = ["method", "arena", "robots", "seeds", "fresh", "learned", "oracle"]
    header += ["learned - fresh", "Wilcoxon p", "learning's share", "verdict"]
    out += [table(header, body), ""]
    for arena in experiment.sweep.arenas:
        name = f"{experiment.name}_fresh_{arena}{tail}.png"
        out.append(f"![learned vs fresh vs oracle {arena}]({figures}/{name})")
    return [*out, ""]


def _rewarded_lines(experiment: Experiment) -> list[Line]:
    """One line per method: the default variant, the delta reward (fixed methods: none)."""
    base = tuple(sorted(experiment.robot.items()))
    chosen: dict[str, Line] = {}
    for line in all_lines(experiment):
        if line.learns and (line.reward != "delta" or line.robot != base):
            continue
        chosen.setdefault(line.method, line)
    return list(chosen.values())


def methods_correlation(experiment, rows, arena, robots, reading) -> tuple[int, float, float]:
    """(methods, rho, p) across the methods' mean stage reward and mean pucks at a point."""
    xs, ys = [], []
    for line in _rewarded_lines(experiment):
        found = line_rows(experiment, line, arena, robots, rows, reading)
        pairs = [(r["mean_reward"], r["pucks"]) for r in found if _finite(r["mean_reward"])]
        if pairs:
            xs.append(sum(p[0] for p in pairs) / len(pairs))
            ys.append(sum(p[1] for p in pairs) / len(pairs))
    rho, p = spearman(xs, ys)
    return len(xs), rho, p


def method_correlation(runs: list[dict]) -> tuple[int, float, float]:
    """(pairs, rho, p) across one learning line's runs, learned and fresh arms pooled."""
    xs, ys = [], []
    for row in runs:
        for arm in ("learned", "fresh"):
            reward, pucks = arm_value(row, arm, "mean_reward"), arm_value(row, arm)
            if _finite(reward) and pucks is not None:
                xs.append(float(reward))
                ys.append(float(pucks))
    rho, p = spearman(xs, ys)
    return len(xs), rho, p


def _finite(value: object) -> bool:
    return value is not None and not math.isnan(float(value))


def _cell(found: tuple[int, float, float]) -> str:
    n, rho, p = found
    return "–" if math.isnan(rho) else f"{rho:+.2f} (p {fmt_p(p)}, n = {n})"


def reward_section(
    experiment: Experiment, rows: dict, reading: Reading, figures: str, tail: str
) -> list[str]:
    """Spearman's rho of mean stage reward against pucks per point, with the figure."""
    learners = [line for line in _rewarded_lines(experiment) if line.learns]
    body = []
    for arena in experiment.sweep.arenas:
        for n in experiment.sweep.robots:
            across = methods_correlation(experiment, rows, arena, n, reading)
            within = [
                _cell(method_correlation(line_rows(experiment, line, arena, n, rows, reading)))
                for line in learners
            ]
            if across[0] or any(c != "–" for c in within):
                body.append([arena, str(n), _cell(across), *within])
    out = [
        f"### Reward against deliveries ({reading.title})",
        "",
        "Spearman's rank correlation rho between the mean stage reward and the pucks "
        "delivered in the evaluation, with its two-sided p-value (exact by permutation up "
        "to 8 pairs, else scipy's t approximation): across the methods (each method's "
        "mean over seeds; the learning methods with the delta reward, the fixed methods "
        "with the stage bookkeeping's default reward) and, within each learning method, "
        "across its runs' learned and fresh arms pooled (2 pairs per seed). A reward that "
        "tracked deliveries would give rho near +1.",
        "",
    ]
    if not body:
        return [*out, "No stage rewards in these results.", ""]
    header = ["arena", "robots", "across methods"]
    header += [f"within {label_of(line)}" for line in learners]
    out += [table(header, body), ""]
    for arena in experiment.sweep.arenas:
        name = f"{experiment.name}_reward_vs_pucks_{arena}{tail}.png"
        out.append(f"![reward against pucks {arena}]({figures}/{name})")
    return [*out, ""]
