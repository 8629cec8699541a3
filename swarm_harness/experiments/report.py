"""`docs/reproduction.md`, generated from a results directory: claim by claim.

The report says what was run (and what was not), gives for each of the
paper's seven claims the rule used, the numbers and the verdict, compares
the council's sigma read in degrees and in steps, shows the learning curves'
convergence and the memory table, and links the figures. Nothing in it is
written by hand: regenerate it after extending the results.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

import yaml

from swarm_contracts.configio import ConfigError
from swarm_harness.experiments.analysis import (
    all_lines,
    convergence_hours,
    label_of,
    legacy_rows,
    line_points,
    mean_curve,
)
from swarm_harness.experiments.arms import arms_section, reward_section
from swarm_harness.experiments.beyond import beyond_section
from swarm_harness.experiments.claims import ALPHA, MARGIN, ClaimResult
from swarm_harness.experiments.memory_table import ROBOT_RAM_BYTES, memory_rows
from swarm_harness.experiments.plots import suffix
from swarm_harness.experiments.schema import Experiment, Reading
from swarm_harness.experiments.sections import (
    claims_by_reading,
    effects_section,
    matrix_section,
    stages_section,
)
from swarm_harness.experiments.sweep import expand, lines_of

__all__ = ["load_notes", "render_report"]


def _table(header: list[str], body: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in body]
    return "\n".join(lines)


def _without_control(done, rows: dict) -> str:
    """A note when no learning run of the store has a fresh arm (made before it existed)."""
    keys = [run.run_id for run in done if run.learns and run.run_id in rows]
    if not keys or any(rows[k].get("fresh_pucks") is not None for k in keys):
        return ""
    return (
        " **These results predate that protocol: no learning run has a fresh arm, and "
        "the fixed methods' evaluation started without the warm-up.**"
    )


def store_line(experiment: Experiment, rows: dict) -> str:
    """What a store says of itself: its rows, their code versions and summed wall time."""
    values = list(rows.values())
    versions = sorted({str(r.get("code_version") or "unrecorded") for r in values})
    wall = sum(float(r.get("wall_seconds") or 0.0) for r in values)
    named = ", ".join(f"`{v}`" for v in versions) or "none"
    return (
        f"`{experiment.name}` ({experiment.protocol.learning_hours:g} h of learning): "
        f"{len(values)} rows, code version{'s' * (len(versions) > 1)} "
        f"{named}, {wall:,.0f} s of work-item wall time (the rows' wall_seconds summed)"
    )


def _what_was_run(
    experiment: Experiment, rows: dict, command: str, probes: Sequence[tuple] = ()
) -> list[str]:
    runs = expand(experiment)
    done = [run for run in runs if run.run_id in rows or run.legacy_id in rows]
    legacy = legacy_rows(experiment, rows)
    learning = [run for run in done if run.learns]
    steps = sum(_steps(run, rows) for run in done)
    sweep, protocol = experiment.sweep, experiment.protocol
    seeds = sweep.seeds.values()
    out = [
        "## What was run",
        "",
        f"- Experiment `{experiment.name}`: {experiment.description}".rstrip(),
        f"- Arenas: {', '.join(sweep.arenas)}; robots: {', '.join(map(str, sweep.robots))}; "
        f"seeds: {seeds[0]}..{seeds[-1]} ({len(seeds)}).",
        f"- Protocol: {protocol.learning_hours:g} simulated hours of learning (the fixed "
        "methods run the same time as a warm-up: nothing learns, the world runs), then "
        f"learning off and {protocol.evaluation_minutes:g} simulated minutes of evaluation "
        "in the same world (no reset between the phases); the metric is the pucks "
        "delivered during the evaluation. For each learning method the evaluation is run "
        "three times from identical copies of the world and robots at the end of learning: "
        "with the learned tables, with fresh (untrained) ones (the *fresh* control) and "
        "with every asked learner voting dynamic window's choice (the *oracle* bound; "
        "stores made before it have no oracle arm)." + _without_control(done, rows),
        f"- Readings: {', '.join(f'`{r.name}`' for r in experiment.readings)}.",
        f"- Code versions of the rows: {_versions(done, rows)}.",
        "- The stores, as they describe themselves: "
        + "; ".join(store_line(e, r) for e, r in [(experiment, rows), *probes])
        + ".",
        f"- Runs finished: {len(done)} of {len(runs)} ({len(learning)} with a learning phase), "
        f"{steps / 1e9:.2f} billion robot-steps.",
        f"- Made with `{command}`. Sweeps resume: the same command with more seeds "
        "(e.g. `--sweep.seeds.count 20`) runs only the missing runs. The paper's full "
        "protocol (12 h of learning, 20 seeds) runs on a Dask cluster with `python -m "
        "swarm_harness.experiments run config/experiments/paper.yaml --out results/paper "
        "--scheduler tcp://HOST:8786`; then `plots` and `report` regenerate the figures "
        "and this file.",
    ]
    if experiment.world or experiment.robot:
        out.append(
            f"- Settings changed for every run: world {experiment.world or '{}'}, "
            f"robot {experiment.robot or '{}'}."
        )
    if legacy:
        out.append(
            f"- **{legacy} runs of the fixed methods come from the protocol before the "
            "warm-up** (their evaluation started from a fresh world, the learners' after "
            "the learning phase); rerun them to compare like with like."
        )
    if len(done) < len(runs):
        out.append(
            f"- **{len(runs) - len(done)} runs are missing**; their points are left "
            'out, and a claim that needs them says "not run".'
        )
    return [*out, ""]


def _steps(run, rows: dict) -> int:
    """The robot-steps `run` took: without the oracle arm in a store made before it."""
    row = rows.get(run.run_id) or rows.get(run.legacy_id) or {}
    missing = run.learns and row.get("oracle_pucks") is None
    return run.robot_steps - (run.robots * run.evaluation_ticks if missing else 0)


def _versions(done, rows: dict) -> str:
    keys = [run.run_id if run.run_id in rows else run.legacy_id for run in done]
    found = sorted({str(rows[key].get("code_version") or "unrecorded") for key in keys})
    return ", ".join(f"`{v}`" for v in found) if found else "none"


def load_notes(path: str | os.PathLike[str]) -> dict[int, str]:
    """Claim number -> markdown text (the measured cause of a disagreement), from YAML."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as error:
        raise ConfigError(f"{path}: cannot read the claim notes: {error}") from None
    if not isinstance(data, dict) or not all(
        isinstance(k, int) and 1 <= k <= 7 and isinstance(v, str) for k, v in data.items()
    ):
        raise ConfigError(f"{path}: claim notes must map claim numbers 1..7 to text")
    return {int(k): " ".join(v.split()) for k, v in data.items()}


def _notes(results: list[ClaimResult], notes: dict[int, str]) -> list[str]:
    if not notes:
        return []
    out = ["Measured causes, for the claims that disagree (written from these results):", ""]
    out += [f"- Claim {r.number}: {notes[r.number]}" for r in results if r.number in notes]
    return [*out, ""]


def _claims(
    reading: Reading, results: list[ClaimResult], full: bool, notes: dict[int, str]
) -> list[str]:
    out = [
        f"## The seven claims: {reading.title}",
        "",
        'Each claim of the paper (SPEC.md, "What the paper reports"; its plots carry no '
        "numbers) is tested at each point (arena and robot count) it covers, on the "
        'per-seed pucks: "A ahead of B" by a one-sided Welch t-test (H1: mean A > mean '
        'B), "A about the same as B" by an equivalence test (TOST: two one-sided Welch '
        f"tests, margin {MARGIN:.0%} of the reference mean). The p-values of a claim are "
        f"Holm-corrected over its points and read at alpha = {ALPHA}. A point *agrees* "
        "when every test of the claim there is significant, *disagrees* when a test of "
        "the opposite is (B ahead of A; A and B apart by more than the margin), and is "
        "*inconclusive* otherwise (not enough evidence either way). Verdict: *agrees* "
        "(every point agrees), *partly* (some do), *disagrees* (none agrees, some "
        "disagree), *inconclusive* (no point either way), *not run*. Means ± one "
        'standard error; "max p": the largest adjusted p-value of the claim\'s tests '
        "at the point.",
        "",
        _table(
            ["#", "claim", "verdict", "numbers"],
            [[str(r.number), r.claim, f"**{r.verdict}**", r.summary] for r in results],
        ),
        "",
    ]
    if not full:
        return out
    out += _notes(results, notes)
    for result in results:
        out += [
            f"### Claim {result.number}: {result.claim}",
            "",
            f"Rule: {result.rule} Verdict: **{result.verdict}** ({result.summary}).",
            "",
            *([f"Measured cause: {notes[result.number]}", ""] if result.number in notes else []),
            result.table,
            "",
        ]
    return out


def _sigma(experiment: Experiment, rows: dict) -> list[str]:
    out = ["## Council sigma: degrees vs steps", ""]
    comparison = next((c for c in experiment.comparisons if len(c.variants) > 1), None)
    if comparison is None:
        return [*out, "Not part of this experiment.", ""]
    lines = [line for line in lines_of(experiment, comparison) if line.learns]
    body = []
    for arena in experiment.sweep.arenas:
        series = [
            {p.robots: p for p in line_points(experiment, line, arena, rows)} for line in lines
        ]
        for n in experiment.sweep.robots:
            cells = [series[i].get(n) for i in range(len(lines))]
            if all(c is None for c in cells):
                continue
            body.append(
                [arena, str(n)]
                + [
                    "–"
                    if c is None
                    else f"{c.mean:.1f}" + ("" if math.isnan(c.se) else f" ± {c.se:.1f}")
                    for c in cells
                ]
            )
    if not body:
        return [*out, "No runs of this comparison have finished.", ""]
    return [
        *out,
        "Algorithm 1 sets sigma = 2 with direction differences in degrees (the literal "
        "reading, which gives the neighbouring directions almost no weight); the text "
        "says neighbours get a lower Gaussian weight, which sigma = 2 in 45-degree steps "
        "gives. Pucks delivered in the evaluation:",
        "",
        _table(["arena", "robots"] + [label_of(line) for line in lines], body),
        "",
    ]


def _curve_cell(mean, window_h: float, fresh: float | None) -> str:
    if mean.size == 0:
        return "–"
    tail = "" if fresh is None else f"; fresh {fresh:.0f}"
    return _trend(mean, window_h) + tail


def _trend(mean, window_h: float) -> str:
    # Fewer than 8 windows are too few to place a plateau; show the trend only.
    hours = convergence_hours(mean, window_h) if mean.size >= 8 else math.nan
    quarter = max(2, mean.size // 4) if mean.size >= 4 else 1
    trend = f"{mean[:quarter].mean():.0f} → {mean[-quarter:].mean():.0f}"
    if math.isnan(hours):
        return trend
    return ("not yet" if math.isinf(hours) else f"{hours:.1f} h") + f" ({trend})"


def _curves(experiment: Experiment, rows: dict, figures: str, heading: str) -> list[str]:
    protocol = experiment.protocol
    window_h = protocol.curve_window_minutes / 60.0
    per_window = protocol.curve_window_minutes / protocol.evaluation_minutes
    body = []
    for line in (line for line in all_lines(experiment) if line.learns):
        for arena in experiment.sweep.arenas:
            fresh = {
                p.robots: p.mean * per_window
                for p in line_points(experiment, line, arena, rows, "fresh_pucks")
            }
            cells = [
                _curve_cell(
                    mean_curve(experiment, line, arena, n, rows)[0], window_h, fresh.get(n)
                )
                for n in experiment.sweep.robots
            ]
            if any(c != "–" for c in cells):
                body.append([label_of(line, True, False), arena, *cells])
    seeds = experiment.sweep.seeds.values()
    out = [
        heading,
        "",
        f"{experiment.description} Pucks delivered per "
        f"{experiment.protocol.curve_window_minutes:g} simulated minutes through "
        f"{experiment.protocol.learning_hours:g} simulated hours of learning, mean over "
        f"seeds {seeds[0]}..{seeds[-1]}. Each cell: the mean pucks per window in the first "
        "and the last quarter of the learning phase (at least two windows each), and, for "
        "curves of 8 windows or more, the simulated hours after which the curve stays "
        "within 10 % of its plateau (the mean of its last quarter; three-window running "
        'mean; "not yet": still moving at the end); "fresh": the fresh-table evaluation\'s '
        "pucks per window (its pucks scaled to one window), the baseline learning has to "
        "beat; dashed in the figures.",
        "",
    ]
    if body:
        header = ["method", "arena"] + [f"{n} robots" for n in experiment.sweep.robots]
        out += [_table(header, body), ""]
    for arena in experiment.sweep.arenas:
        out.append(f"![learning curves {arena}]({figures}/{experiment.name}_curves_{arena}.png)")
    return [*out, ""]


def _memory(experiment: Experiment, rows: dict, figures: str) -> list[str]:
    table = memory_rows(experiment, rows)
    ram = ", ".join(f"{name} {size / 1024:g} KB" for name, size in ROBOT_RAM_BYTES.items())
    out = [
        "## Memory",
        "",
        "Learner state per robot (the robot core's accounting, `python -m "
        "swarm_rl.memory`: float64 values and int64 counts here; compact: 4-byte values, "
        "2-byte counts), the bytes measured on the learners of this sweep's runs, and the "
        f"robots of the paper's Table 1 whose RAM holds the compact layout ({ram}).",
        "",
    ]
    if table:
        header = list(table[0])
        out += [_table(header, [[row[k] for k in header] for row in table]), ""]
    return out


def _figures(experiment: Experiment, figures: str, reading: Reading) -> list[str]:
    tail = suffix(experiment, reading)
    out = [f"## Figures: {reading.title}", ""]
    for comparison in experiment.comparisons:
        out.append(f"### {comparison.title or comparison.name}")
        out.append("")
        for arena in experiment.sweep.arenas:
            name = f"{experiment.name}_{comparison.name}_{arena}{tail}.png"
            out.append(f"![{comparison.name} {arena}]({figures}/{name})")
        out.append("")
    return out


def render_report(
    experiment: Experiment,
    rows: dict,
    figures_dir: Path,
    report_path: Path,
    command: str,
    probes: Sequence[tuple[Experiment, dict]] = (),
    readings: Sequence[str] | None = None,
    notes: dict[int, str] | None = None,
    existing_figures_only: bool = False,
    beyond: Sequence[tuple[Experiment, dict, str]] = (),
) -> str:
    """The report's markdown; figure links are relative to `report_path`'s directory.

    `probes` are other experiments (with their rows) whose learning curves are
    shown too, e.g. the longer learning phases that chose this one's.
    `readings` (default: all) are the readings reported; the first is shown in
    full, the others by the matrix, their claims and their key tables.
    `beyond` are experiments of readings beyond the paper (with their rows and
    their figures' directory relative to the report), in a section of their own.
    """
    chosen = [experiment.reading(n) for n in readings] if readings else experiment.readings
    chosen = list(chosen)
    results = claims_by_reading(experiment, rows, chosen)
    figures = os.path.relpath(figures_dir, report_path.parent)
    parts = [
        "# Reproduction of the paper's claims",
        "",
        "Generated by `python -m swarm_harness.experiments report` from the results store; do "
        "not edit by hand.",
        "",
    ]
    stores = [*probes, *((e, r) for e, r, _ in beyond)]
    parts += _what_was_run(experiment, rows, command, stores)
    parts += matrix_section(chosen, results)
    parts += effects_section(experiment, rows, chosen)
    for index, reading in enumerate(chosen):
        full = index == 0
        parts += _claims(reading, results[reading.name], full, notes or {})
        tail = suffix(experiment, reading)
        parts += arms_section(experiment, rows, reading, figures, tail)
        parts += reward_section(experiment, rows, reading, figures, tail)
        parts += stages_section(experiment, rows, reading) if full else []
        if full:
            parts += _sigma(experiment, rows)
            parts += _curves(experiment, rows, figures, "## Learning curves")
            for probe, rows_of in probes:
                parts += _curves(
                    probe, rows_of, figures, f"## Learning-curve probe `{probe.name}`"
                )
                hours = f"{probe.protocol.learning_hours:g} h of learning, `{probe.name}`"
                first = probe.reading()
                parts += arms_section(
                    probe, rows_of, first, figures, suffix(probe, first), title=hours
                )
                parts += reward_section(probe, rows_of, first, figures, suffix(probe, first))
            parts += _memory(experiment, rows, figures)
        parts += _figures(experiment, figures, reading)
    parts += beyond_section(list(beyond)) if beyond else []
    if existing_figures_only:  # figures made for some readings only: no broken links
        parts = [p for p in parts if not _missing_figure(p, report_path.parent)]
    return "\n".join(parts).rstrip() + "\n"


def _missing_figure(line: str, base: Path) -> bool:
    """Whether `line` is a markdown image whose file does not exist (relative to `base`)."""
    if not (line.startswith("![") and line.endswith(")") and "](" in line):
        return False
    return not (base / line[line.rindex("](") + 2 : -1]).exists()
