"""Verdicts from named tests: the building blocks of `claims`.

The paper's plots carry no numbers, so each claim is turned into named tests
(`swarm_harness.experiments.stats`) at each point (arena and robot count) it
covers: "A ahead of B" by a one-sided Welch t-test, "A about the same as B"
by an equivalence test (TOST, margin 15 % of the reference mean). A claim's
p-values are Holm-corrected over its points, read at alpha = 0.05. A point
*agrees* when every test of the claim there is significant, *disagrees*
when a test of the opposite is (B ahead of A; A and B apart by more than
the margin), and is *inconclusive* otherwise. The claim's verdict:
*agrees* (every point agrees), *partly* (some do), *disagrees* (none agrees,
some disagree), *inconclusive* (no point either way), *not run* (no data).
A claim of several parts (5, 6) agrees when every part does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from swarm_harness.experiments.analysis import Point, all_lines, line_points
from swarm_harness.experiments.schema import Experiment, Reading
from swarm_harness.experiments.stats import ALPHA, MARGIN, beyond, greater, holm, tost
from swarm_rl import registry

__all__ = ["Check", "ClaimResult", "Data", "combine", "judge", "tally"]

# The methods the paper compares head to head (claims 1, 2, 4, 5): the claims name the
# methods they are about; labels, learning and action spaces come from the registry.
HEAD_TO_HEAD: tuple[str, ...] = (
    "modular",
    "random",
    "dynamic_window",
    "r_learning",
    "q_learning_ct",
)
AGREES, DISAGREES, INCONCLUSIVE = "agrees", "disagrees", "inconclusive"


@dataclass(frozen=True)
class Check:
    """One test of a claim at one point: the p-values of the claim and of its opposite."""

    point: str
    p_for: float
    p_against: float


@dataclass(frozen=True)
class ClaimResult:
    """One claim: its text, the tests used, the verdict, its key numbers and a table."""

    number: int
    claim: str
    rule: str
    verdict: str
    summary: str
    table: str
    key: str = ""
    """The few numbers shown in the readings-by-claims matrix."""

    @property
    def cell(self) -> str:
        """The matrix cell: the verdict and its key numbers."""
        return f"**{self.verdict}**" + (f" ({self.key})" if self.key else "")


def judge(checks: list[Check]) -> tuple[str, dict[str, str], list[float]]:
    """(verdict, status per point, Holm-adjusted p_for per check) of one claim's checks."""
    if not checks:
        return "not run", {}, []
    p_for = holm([c.p_for for c in checks])
    p_against = holm([c.p_against for c in checks])
    status: dict[str, str] = {}
    for check, pf, pa in zip(checks, p_for, p_against, strict=True):
        held = pf < ALPHA  # False for NaN
        previous = status.get(check.point, AGREES)
        if pa < ALPHA or previous == DISAGREES:
            status[check.point] = DISAGREES
        elif not held or previous == INCONCLUSIVE:
            status[check.point] = INCONCLUSIVE
        else:
            status[check.point] = AGREES
    counts = [list(status.values()).count(s) for s in (AGREES, DISAGREES)]
    if counts[0] == len(status):
        verdict = AGREES
    elif counts[0]:
        verdict = "partly"
    elif counts[1]:
        verdict = DISAGREES
    else:
        verdict = INCONCLUSIVE
    return verdict, status, p_for


def combine(verdicts: list[str]) -> str:
    """The verdict of a claim of several parts."""
    if "not run" in verdicts:
        return "not run"
    return verdicts[0] if len(set(verdicts)) == 1 else "partly"


def tally(status: dict[str, str]) -> str:
    """ "a agree, d disagree, i inconclusive of n points"."""
    values = list(status.values())
    counts = [values.count(s) for s in (AGREES, DISAGREES, INCONCLUSIVE)]
    return f"{counts[0]} agree, {counts[1]} disagree, {counts[2]} inconclusive of {len(values)}"


class Data:
    """Points per (method, reward, actions, arena) -> {robots: Point}, default variants only."""

    def __init__(self, experiment: Experiment, rows: dict, reading: Reading | None) -> None:
        self.experiment = experiment
        self.rows = rows
        self.reading = reading
        self.lines = {
            (line.method, line.reward, line.actions): line
            for line in all_lines(experiment)
            if line.robot == tuple(sorted(experiment.robot.items())) or not line.learns
        }

    def get(self, method: str, arena: str, reward: str = "delta") -> dict[int, Point]:
        """Points of a method (learning methods: `reward`, their own action space)."""
        declared = registry.get(method)
        actions = declared.action_space
        key = (method, reward, actions) if declared.learns else (method, "none", "none")
        line = self.lines.get(key)
        if line is None or arena not in self.experiment.sweep.arenas:
            return {}
        points = line_points(self.experiment, line, arena, self.rows, reading=self.reading)
        return {p.robots: p for p in points}

    @property
    def robots(self) -> tuple[int, ...]:
        """The sweep's robot counts."""
        return self.experiment.sweep.robots


def fmt(p: Point | None) -> str:
    """Mean ± standard error."""
    if p is None:
        return "–"
    se = "" if math.isnan(p.se) else f" ± {p.se:.1f}"
    return f"{p.mean:.1f}{se}"


def fmt_p(p: float) -> str:
    """A p-value for a table."""
    return "–" if math.isnan(p) else ("< 0.001" if p < 0.001 else f"{p:.3f}")


def table(header: list[str], body: list[list[str]]) -> str:
    """A markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in body]
    return "\n".join(lines)


def ahead(point: str, a: Point, b: Point) -> Check:
    """ "a ahead of b" at `point`: one-sided Welch both ways."""
    return Check(point, greater(a.values, b.values), greater(b.values, a.values))


def same(point: str, a: Point, b: Point, reference: float) -> Check:
    """ "a about the same as b" at `point`: TOST and its opposite, margin MARGIN x reference."""
    margin = MARGIN * abs(reference)
    return Check(point, tost(a.values, b.values, margin), beyond(a.values, b.values, margin))


def worst(p_for: list[float], checks: list[Check], point: str) -> str:
    """The largest adjusted p-value of the claim's tests at `point`."""
    values = [p for p, c in zip(p_for, checks, strict=True) if c.point == point]
    return fmt_p(max(values)) if values else "–"
