"""The figures (PNG, matplotlib's Agg backend): the paper's comparisons per arena,
the learning curves (with the fresh-table evaluation beside them), learned vs
fresh tables vs the oracle, stage reward against deliveries, and the memory
table; per reading (the first reading's files
have no suffix, the others' end in ``_<reading>``).

Every figure is drawn from the results store and the experiment file alone;
a robot count with no finished run is left out of its line, and a figure
says in its title how many seeds its points average.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display; must precede pyplot
import matplotlib.pyplot as plt

from swarm_harness.experiments.analysis import (
    all_lines,
    label_of,
    line_points,
    line_rows,
    mean_curve,
)
from swarm_harness.experiments.memory_table import memory_rows
from swarm_harness.experiments.schema import Comparison, Experiment, Reading
from swarm_harness.experiments.stats import paired_interval
from swarm_harness.experiments.sweep import lines_of

__all__ = [
    "ARENA_NAMES",
    "comparison_figure",
    "curves_figure",
    "fresh_figure",
    "memory_figure",
    "plot_all",
    "reward_figure",
    "suffix",
]

ARENA_NAMES = {
    "arena1": "Arena 1 (base in the centre)",
    "arena2": "Arena 2 (base in a corner)",
    "arena3": "Arena 3 (two bases)",
}
DPI = 110


def suffix(experiment: Experiment, reading: Reading | None) -> str:
    """File-name suffix of a reading's figures: none for the first (reference) reading."""
    if reading is None or reading.name == experiment.readings[0].name:
        return ""
    return f"_{reading.name}"


def _subtitle(reading: Reading | None) -> str:
    return "" if reading is None or reading.name == "default" else f"; reading: {reading.title}"


def comparison_figure(
    experiment: Experiment,
    comparison: Comparison,
    arena: str,
    rows: dict,
    path: Path,
    reading: Reading | None = None,
) -> bool:
    """Pucks delivered vs robots, one line per method; False if there was no data."""
    lines = lines_of(experiment, comparison)
    with_reward = len(comparison.rewards) > 1
    with_actions = len(comparison.actions) > 1
    figure, axes = plt.subplots(figsize=(6.4, 4.4))
    seeds = set()
    drawn = False
    for index, line in enumerate(lines):
        points = line_points(experiment, line, arena, rows, reading=reading)
        if not points:
            continue
        drawn = True
        seeds.update(p.n for p in points)
        axes.errorbar(
            [p.robots for p in points],
            [p.mean for p in points],
            yerr=[0.0 if math.isnan(p.se) else p.se for p in points],
            marker="os^vDP*X"[index % 8],
            capsize=3,
            label=label_of(line, with_reward, with_actions),
        )
    if drawn:
        axes.set_xlabel("Number of robots")
        axes.set_ylabel(f"Pucks delivered in {experiment.protocol.evaluation_minutes:g} min")
        axes.set_xticks(list(experiment.sweep.robots))
        axes.grid(alpha=0.3)
        axes.legend(fontsize=8)
        shown = f"{min(seeds)}" if min(seeds) == max(seeds) else f"{min(seeds)}-{max(seeds)}"
        axes.set_title(
            f"{comparison.title or comparison.name}\n{ARENA_NAMES.get(arena, arena)}; "
            f"mean ± SE over {shown} seeds; learning {experiment.protocol.learning_hours:g} h"
            + _subtitle(reading).replace("; reading", "\nreading"),
            fontsize=9,
        )
        figure.tight_layout()
        path.parent.mkdir(parents=True, exist_ok=True)
        figure.savefig(path, dpi=DPI)
    plt.close(figure)
    return drawn


def curves_figure(
    experiment: Experiment, arena: str, rows: dict, path: Path, reading: Reading | None = None
) -> bool:
    """Learning curves of every learning line, one panel per robot count; beside each,
    dashed, the fresh-table evaluation's pucks per window (its pucks scaled to a window)."""
    lines = [line for line in all_lines(experiment) if line.learns]
    counts = list(experiment.sweep.robots)
    columns = min(3, len(counts))
    rows_n = math.ceil(len(counts) / columns)
    figure, grid = plt.subplots(
        rows_n, columns, figsize=(4.2 * columns, 3.0 * rows_n), squeeze=False, sharex=True
    )
    protocol = experiment.protocol
    window_h = protocol.curve_window_minutes / 60.0
    per_window = protocol.curve_window_minutes / protocol.evaluation_minutes
    drawn = False
    for panel, robots in enumerate(counts):
        axes = grid[panel // columns][panel % columns]
        for index, line in enumerate(lines):
            mean, se, n = mean_curve(experiment, line, arena, robots, rows, reading)
            if n == 0:
                continue
            drawn = True
            hours = [(i + 1) * window_h for i in range(mean.size)]
            colour = f"C{index % 10}"
            axes.plot(hours, mean, color=colour, label=label_of(line, True, False))
            axes.fill_between(hours, mean - se, mean + se, color=colour, alpha=0.2)
            fresh = line_points(experiment, line, arena, rows, "fresh_pucks", reading)
            level = [p.mean * per_window for p in fresh if p.robots == robots]
            if level:
                axes.axhline(level[0], color=colour, linestyle="--", linewidth=1)
        axes.set_title(f"{robots} robots", fontsize=9)
        axes.grid(alpha=0.3)
    for panel in range(len(counts), rows_n * columns):
        grid[panel // columns][panel % columns].axis("off")
    if drawn:
        grid[0][0].legend(fontsize=7)
        figure.supxlabel("Simulated hours of learning")
        figure.supylabel(f"Pucks per {protocol.curve_window_minutes:g} min")
        figure.suptitle(
            f"Learning curves, {ARENA_NAMES.get(arena, arena)} (mean ± SE; dashed: fresh "
            f"tables' evaluation){_subtitle(reading)}",
            fontsize=10,
        )
        figure.tight_layout()
        path.parent.mkdir(parents=True, exist_ok=True)
        figure.savefig(path, dpi=DPI)
    plt.close(figure)
    return drawn


def _differences(experiment, line, arena, rows, reading) -> list[tuple[int, float, float]]:
    """(robots, mean, 95 % CI half-width) of learned - fresh, paired by seed."""
    out = []
    for robots in experiment.sweep.robots:
        found = line_rows(experiment, line, arena, robots, rows, reading)
        d = [r["pucks"] - r["fresh_pucks"] for r in found if r.get("fresh_pucks") is not None]
        if d:
            mean, low, high = paired_interval(d)
            out.append((robots, mean, 0.0 if math.isnan(low) else high - mean))
    return out


def fresh_figure(
    experiment: Experiment, arena: str, rows: dict, path: Path, reading: Reading | None = None
) -> bool:
    """Per learning line: evaluation pucks with learned (solid) and fresh (dashed) tables
    and the oracle (dotted, where the store has it) vs robots (left), and learned -
    fresh with its paired 95 % CI (right); False if there was no fresh arm."""
    figure, (left, right) = plt.subplots(1, 2, figsize=(11.0, 5.2))
    drawn = False
    for index, line in enumerate(line for line in all_lines(experiment) if line.learns):
        fresh = line_points(experiment, line, arena, rows, "fresh_pucks", reading)
        if not fresh:
            continue
        drawn = True
        learned = line_points(experiment, line, arena, rows, "pucks", reading)
        oracle = line_points(experiment, line, arena, rows, "oracle_pucks", reading)
        colour, label = f"C{index % 10}", label_of(line, True, True)
        for points, style in ((learned, "-"), (fresh, "--"), (oracle, ":")):
            left.errorbar(
                [p.robots for p in points], [p.mean for p in points],
                yerr=[0.0 if math.isnan(p.se) else p.se for p in points],
                color=colour, linestyle=style, marker={"-": "o", "--": "x"}.get(style, "^"),
                capsize=2,
            )  # fmt: skip
        diff = _differences(experiment, line, arena, rows, reading)
        right.errorbar(
            [d[0] for d in diff], [d[1] for d in diff], yerr=[d[2] for d in diff],
            color=colour, marker="o", capsize=3, label=label,
        )  # fmt: skip
    if drawn:
        minutes = experiment.protocol.evaluation_minutes
        left.set_ylabel(
            f"Pucks in {minutes:g} min (solid: learned, dashed: fresh, dotted: oracle; ± SE)",
            fontsize=8,
        )
        right.set_ylabel("Learned - fresh pucks (paired by seed, 95 % t CI)")
        right.axhline(0.0, color="black", linewidth=0.8)
        for axes in (left, right):
            axes.set_xlabel("Number of robots")
            axes.set_xticks(list(experiment.sweep.robots))
            axes.grid(alpha=0.3)
        figure.legend(loc="lower center", ncol=3, fontsize=7)
        figure.suptitle(
            f"Learned vs fresh tables vs oracle, {ARENA_NAMES.get(arena, arena)}; learning "
            f"{experiment.protocol.learning_hours:g} h{_subtitle(reading)}",
            fontsize=10,
        )
        figure.tight_layout(rect=(0, 0.12, 1, 1))
        path.parent.mkdir(parents=True, exist_ok=True)
        figure.savefig(path, dpi=DPI)
    plt.close(figure)
    return drawn


def reward_figure(
    experiment: Experiment, arena: str, rows: dict, path: Path, reading: Reading | None = None
) -> bool:
    """Per robot count: each run's mean stage reward against its pucks, one colour per
    method (learning methods: learned arm filled, fresh arm hollow), titled with
    Spearman's rho across the methods; False if no run has a stage reward."""
    from swarm_harness.experiments.arms import methods_correlation

    counts = list(experiment.sweep.robots)
    columns = min(3, len(counts))
    lines_n = math.ceil(len(counts) / columns)
    figure, grid = plt.subplots(
        lines_n, columns, figsize=(4.0 * columns, 3.4 * lines_n), squeeze=False
    )
    drawn = False
    for axes, n in zip(grid.flat, counts, strict=False):
        for index, line in enumerate(all_lines(experiment)):
            if line.learns and line.reward != "delta":
                continue
            found = line_rows(experiment, line, arena, n, rows, reading)
            colour = f"C{index % 10}"
            for arm, face in (("", colour), ("fresh_", "none")):
                pairs = [
                    (r[f"{arm}mean_reward"], r[f"{arm}pucks"]) for r in found
                    if r.get(f"{arm}pucks") is not None and r.get(f"{arm}mean_reward") is not None
                ]  # fmt: skip
                if pairs:
                    drawn = True
                    axes.scatter(
                        [p[0] for p in pairs], [p[1] for p in pairs], s=14, edgecolors=colour,
                        facecolors=face, label=label_of(line) if arm == "" and n == counts[0]
                        else None,
                    )  # fmt: skip
        methods, rho, p = methods_correlation(experiment, rows, arena, n, reading)
        across = "–" if math.isnan(rho) else f"{rho:+.2f} (p {p:.2f}, {methods} methods)"
        axes.set_title(f"{n} robots: rho across methods {across}", fontsize=8)
        axes.set_xlabel("Mean stage reward", fontsize=8)
        axes.set_ylabel("Pucks in the evaluation", fontsize=8)
        axes.grid(alpha=0.3)
    for axes in list(grid.flat)[len(counts) :]:
        axes.axis("off")
    if drawn:
        figure.legend(loc="lower center", ncol=4, fontsize=7)
        figure.suptitle(
            f"Stage reward against deliveries, {ARENA_NAMES.get(arena, arena)} (filled: "
            f"learned or fixed, hollow: fresh tables){_subtitle(reading)}",
            fontsize=10,
        )
        figure.tight_layout(rect=(0, 0.08, 1, 1))
        path.parent.mkdir(parents=True, exist_ok=True)
        figure.savefig(path, dpi=DPI)
    plt.close(figure)
    return drawn


def memory_figure(experiment: Experiment, rows: dict, path: Path) -> bool:
    """The memory table as an image: states and bytes per robot, and which robots fit."""
    table = memory_rows(experiment, rows)
    if not table:
        return False
    header = list(table[0].keys())
    cells = [[str(row[key]) for key in header] for row in table]
    figure, axes = plt.subplots(figsize=(11, 0.45 * (len(cells) + 2)))
    axes.axis("off")
    drawn = axes.table(cellText=cells, colLabels=header, loc="center", cellLoc="left")
    drawn.auto_set_font_size(False)
    drawn.set_fontsize(8)
    drawn.auto_set_column_width(list(range(len(header))))
    axes.set_title("Learner memory per robot")
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(figure)
    return True


def plot_all(
    experiment: Experiment, rows: dict, out: Path, readings: list[str] | None = None
) -> list[Path]:
    """Every figure of every reading (or of `readings`) into `out`; the files written."""
    written = []
    chosen = [experiment.reading(name) for name in readings] if readings else None
    for reading in chosen or experiment.readings:
        tail = suffix(experiment, reading)
        for comparison in experiment.comparisons:
            for arena in experiment.sweep.arenas:
                path = out / f"{experiment.name}_{comparison.name}_{arena}{tail}.png"
                if comparison_figure(experiment, comparison, arena, rows, path, reading):
                    written.append(path)
        figures = (
            ("curves", curves_figure),
            ("fresh", fresh_figure),
            ("reward_vs_pucks", reward_figure),
        )
        for kind, draw in figures:
            for arena in experiment.sweep.arenas:
                path = out / f"{experiment.name}_{kind}_{arena}{tail}.png"
                if draw(experiment, arena, rows, path, reading):
                    written.append(path)
    path = out / f"{experiment.name}_memory.png"
    if memory_figure(experiment, rows, path):
        written.append(path)
    return written
