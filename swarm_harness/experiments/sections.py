"""The report's sections on readings and on what learning adds.

- the matrix: the seven claims by the readings, each cell the verdict with
  its key numbers;
- (the three evaluation arms and reward against deliveries: `arms`);
- the stage statistics per method: C, P, C/(C+P) and the reward per stage;
- each reading's effect against its base: per line, the mean change of the
  pucks over the points, and at how many points a two-sided Welch test
  (Holm-corrected over the line's points) finds it up or down.
"""

from __future__ import annotations

import math

from swarm_harness.experiments.analysis import all_lines, label_of, line_points, line_rows
from swarm_harness.experiments.claims import ClaimResult, check_claims
from swarm_harness.experiments.schema import Experiment, Reading
from swarm_harness.experiments.stats import ALPHA, greater, holm
from swarm_harness.experiments.verdicts import table

__all__ = [
    "claims_by_reading",
    "effects_section",
    "matrix_section",
    "stages_section",
]

STAGE_COLUMNS = (
    ("mean_c_s", "C per stage, s", "{:.2f}"),
    ("mean_p_s", "P per stage, s", "{:.2f}"),
    ("c_fraction", "C / (C + P)", "{:.3f}"),
    ("mean_reward", "reward per stage", "{:.2f}"),
    ("completed", "completed stages", "{:.0f}"),
)
"""The stage statistics shown per method: (column, name, format)."""


def claims_by_reading(
    experiment: Experiment, rows: dict, readings: list[Reading]
) -> dict[str, list[ClaimResult]]:
    """The claims checked under each reading, by reading name."""
    return {r.name: check_claims(experiment, rows, r) for r in readings}


def matrix_section(readings: list[Reading], results: dict[str, list[ClaimResult]]) -> list[str]:
    """The seven claims (rows) by the readings (columns)."""
    header = ["#", "claim"] + [r.title for r in readings]
    body = []
    for index, first in enumerate(results[readings[0].name]):
        cells = [results[r.name][index].cell for r in readings]
        body.append([str(first.number), first.claim, *cells])
    described = [
        f"- **{r.title}** (`{r.name}`): {r.description or 'no overrides'}"
        + _overrides(r)
        for r in readings
    ]  # fmt: skip
    return [
        "## The claims by the readings",
        "",
        "Each cell: the verdict and its key numbers (differences as a percentage of the "
        "reference; for the tests, see the claims below).",
        "",
        table(header, body),
        "",
        *described,
        "",
    ]


def _overrides(reading: Reading) -> str:
    parts = [f"world {reading.world}"] if reading.world else []
    parts += [f"robot {reading.robot}"] if reading.robot else []
    if not parts:
        return ""
    scope = ", ".join(reading.applies_to) if reading.applies_to else "every method"
    return f" — sets {'; '.join(parts)} for {scope}."


def _number(form: str, point) -> str:
    if point is None or math.isnan(point.mean):
        return "–"
    return form.format(point.mean)


def stages_section(experiment: Experiment, rows: dict, reading: Reading) -> list[str]:
    """Per arena: C, P, C/(C+P), reward and completed stages per method and robot count."""
    counts = experiment.sweep.robots
    out = [
        f"### Collision stages per method ({reading.title})",
        "",
        "Evaluation phase, mean over seeds of each run's value: the mean collision time C "
        "and productive time P per completed stage, the fraction C / (C + P) of the summed "
        "times, the mean reward per completed stage (the method's own reward; none for "
        "the fixed methods, which still run the stage bookkeeping with the default "
        "reward), and the completed stages of the whole swarm.",
        "",
    ]
    for arena in experiment.sweep.arenas:
        body = []
        for line in all_lines(experiment):
            for column, name, form in STAGE_COLUMNS:
                points = {
                    p.robots: p
                    for p in line_points(experiment, line, arena, rows, column, reading)
                }
                if points:
                    cells = [_number(form, points.get(n)) for n in counts]
                    body.append([label_of(line, True, True), name, *cells])
        if body:
            header = ["method", "quantity"] + [f"{n} robots" for n in counts]
            out += [f"*{arena}*", "", table(header, body), ""]
    return out


def _effect_cell(experiment, line, rows, reading: Reading, reference: Reading) -> str:
    """Mean % change of the line's pucks under `reading` against `reference`, and the
    points a two-sided Welch test (Holm over the line's points) finds up or down."""
    changes, pvalues, signs = [], [], []
    for arena in experiment.sweep.arenas:
        for n in experiment.sweep.robots:
            a = [r["pucks"] for r in line_rows(experiment, line, arena, n, rows, reading)]
            b = [r["pucks"] for r in line_rows(experiment, line, arena, n, rows, reference)]
            if not a or not b or sum(b) == 0:
                continue
            changes.append(100.0 * (sum(a) / len(a)) / (sum(b) / len(b)) - 100.0)
            up, down = greater(a, b), greater(b, a)
            pvalues.append(min(1.0, 2.0 * min(up, down)))
            signs.append(1 if up < down else -1)
    if not changes:
        return "–"
    adjusted = holm(pvalues)
    ups = sum(p < ALPHA and s > 0 for p, s in zip(adjusted, signs, strict=True))
    downs = sum(p < ALPHA and s < 0 for p, s in zip(adjusted, signs, strict=True))
    mean = sum(changes) / len(changes)
    return f"{mean:+.0f} % (up {ups}, down {downs} of {len(changes)})"


def effects_section(experiment: Experiment, rows: dict, readings: list[Reading]) -> list[str]:
    """Each reading against its base (or the first reading): the pucks, line by line."""
    lines = [line for line in all_lines(experiment) if line.comparison != "council_sigma"]
    header = ["reading", "against"] + [label_of(line, True) for line in lines]
    body = []
    for reading in readings[1:]:
        reference = experiment.reading(reading.base) if reading.base else readings[0]
        cells = [
            _effect_cell(experiment, line, rows, reading, reference)
            if reading.applies(line.method)
            else "(not this method)"
            for line in lines
        ]
        body.append([reading.title, reference.title, *cells])
    if not body:
        return []
    return [
        "## What each reading changes",
        "",
        "Pucks delivered in the evaluation under each reading against the reading it "
        "changes (its base; the first reading for those without one): per line, the mean "
        "over the points (arena x robot count) of the change in the mean over seeds, and "
        f"at how many points a two-sided Welch t-test, Holm-corrected over the line's "
        f"points at alpha = {ALPHA:g}, finds it up or down.",
        "",
        table(header, body),
        "",
    ]
