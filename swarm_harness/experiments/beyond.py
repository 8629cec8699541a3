"""The report's section on readings beyond the paper (issue 23).

Each experiment given (e.g. config/experiments/beyond.yaml run with 0.5 h
and with 2 h of learning) holds readings that are not the paper's; its
first reading is the reference (the defaults). Per reading, learning time,
learning line and point: the three arms (`arms.arm_point`), whether learned
beats fresh (one-sided Wilcoxon signed-rank, seeds paired), learning's
share of the gap to the oracle, and the learned arm against the reference
reading's learned arm (same seeds, so the same start; paired t interval).
"""

from __future__ import annotations

from swarm_harness.experiments.analysis import all_lines, label_of, line_rows
from swarm_harness.experiments.arms import ARMS_TEXT, arm_point, share_cell
from swarm_harness.experiments.schema import Experiment, Reading
from swarm_harness.experiments.stats import ALPHA, MARGIN, holm, paired_interval, tost
from swarm_harness.experiments.verdicts import fmt, fmt_p, table

__all__ = ["beyond_section"]


def _against_reference(experiment, line, arena, n, rows, reading, reference) -> str:
    """Learned pucks under `reading` minus under `reference`, paired by seed."""
    if reading.name == reference.name:
        return "(reference)"
    mine = {r["seed"]: r["pucks"] for r in line_rows(experiment, line, arena, n, rows, reading)}
    base = {r["seed"]: r["pucks"] for r in line_rows(experiment, line, arena, n, rows, reference)}
    d = [mine[s] - base[s] for s in sorted(mine) if s in base]
    if not d:
        return "–"
    mean, low, high = paired_interval(d)
    return f"{mean:+.1f} [{low:+.1f}, {high:+.1f}]" if d[1:] else f"{mean:+.1f}"


def _against_window(experiment, arena, n, rows, reading, learned) -> str:
    """Claim 3's test at one point: the learned arm equivalent to dynamic window (TOST,
    margin MARGIN of dynamic window's mean; not corrected over points)."""
    window = next((x for x in all_lines(experiment) if x.method == "dynamic_window"), None)
    if window is None:
        return "–"
    found = [r["pucks"] for r in line_rows(experiment, window, arena, n, rows, reading)]
    if not found:
        return "–"
    mean = sum(found) / len(found)
    p = tost(learned.values, found, MARGIN * mean)
    same = "equivalent" if p < ALPHA else "not shown"
    return f"{100 * (learned.mean / mean - 1):+.0f} % (TOST p {fmt_p(p)}: {same})"


def _rows_of(experiment: Experiment, rows: dict, reading: Reading) -> tuple[list, list]:
    """The table's rows of `reading` and their Wilcoxon p-values (learned > fresh)."""
    reference = experiment.readings[0]
    hours = f"{experiment.protocol.learning_hours:g} h"
    body, pvalues = [], []
    for line in (line for line in all_lines(experiment) if line.learns):
        for arena in experiment.sweep.arenas:
            for n in experiment.sweep.robots:
                found = line_rows(experiment, line, arena, n, rows, reading)
                arms = arm_point(n, found)
                if arms is None:
                    continue
                mean, low, high = arms.difference
                pvalues.append(arms.p_greater)
                body.append(
                    [
                        reading.title,
                        hours,
                        label_of(line),
                        arena,
                        str(n),
                        str(arms.learned.n),
                        fmt(arms.fresh),
                        fmt(arms.learned),
                        fmt(arms.oracle),
                        f"{mean:+.1f} [{low:+.1f}, {high:+.1f}]",
                        fmt_p(arms.p_greater),
                        share_cell(arms.share),
                        arms.verdict,
                        _against_reference(experiment, line, arena, n, rows, reading, reference),
                        _against_window(experiment, arena, n, rows, reading, arms.learned),
                    ]
                )
    return body, pvalues


def beyond_section(items: list[tuple[Experiment, dict, str]]) -> list[str]:
    """Every reading of every experiment in `items` ((experiment, rows, its figures'
    directory relative to the report)), by reading, then learning time."""
    out = [
        "## Beyond the paper",
        "",
        "**These readings are not the paper's**: each changes one modelling choice that "
        "the decomposition into structure, learning and the bound points at, to see "
        'whether the modular learner then learns (docs/model.md, "Beyond the paper"). '
        + ARMS_TEXT
        + " \"Against the defaults\": the learned arm's pucks minus the defaults' learned "
        "arm at the same seed and point (same start; 95 % paired t interval). "
        '"Learned vs dynamic window": claim 3\'s test at the point, the learned arm against '
        f"dynamic window run alongside (TOST, margin {MARGIN:.0%} of dynamic window's mean, "
        f"alpha = {ALPHA:g}, not corrected over points).",
        "",
    ]
    readings: dict[str, Reading] = {}
    for experiment, _, _ in items:
        for reading in experiment.readings:
            readings.setdefault(reading.name, reading)
    out += [
        f"- **{r.title}** (`{r.name}`): {r.description or 'no overrides'}"
        for r in readings.values()
    ]
    out.append("")
    body, pvalues = [], []
    for name in readings:
        for experiment, rows, _ in items:
            names = [r.name for r in experiment.readings]
            if name in names:
                found, ps = _rows_of(experiment, rows, experiment.reading(name))
                body, pvalues = body + found, pvalues + ps
    if not body:
        return [*out, "No runs of these experiments have finished.", ""]
    header = ["reading", "learning", "method", "arena", "robots", "seeds", "fresh"]
    header += ["learned", "oracle", "learned - fresh", "Wilcoxon p", "learning's share"]
    header += ["verdict", "against the defaults", "learned vs dynamic window"]
    wins = sum(row[12] == "learned > fresh" for row in body)
    held = sum(p < ALPHA for p in holm(pvalues))
    out += [
        table(header, body),
        "",
        f"Learned beats fresh (one-sided Wilcoxon, alpha = {ALPHA:g}, per point) at {wins} "
        f"of {len(body)} cells (reading x learning time x point); Holm-corrected over the "
        f"{len(body)} cells, at {held}.",
        "",
    ]
    for experiment, _, figures in items:
        hours = f"{experiment.protocol.learning_hours:g} h"
        for reading in experiment.readings:
            tail = "" if reading.name == experiment.readings[0].name else f"_{reading.name}"
            for arena in experiment.sweep.arenas:
                name = f"{experiment.name}_fresh_{arena}{tail}.png"
                out.append(f"![{reading.name}, {hours}, {arena}]({figures}/{name})")
    return [*out, ""]
