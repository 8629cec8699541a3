"""Statistics over the results store: per line and robot count, mean and standard error.

Everything here reads rows (dicts with the store's columns) and the
experiment's lines; nothing simulates. Shared by the plots and the report.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from swarm_harness.experiments.schema import Experiment, Reading
from swarm_harness.experiments.sweep import Line, expand, lines_of, runs_of_line
from swarm_rl import registry

__all__ = [
    "Point",
    "all_lines",
    "convergence_hours",
    "index_rows",
    "label_of",
    "legacy_rows",
    "line_points",
    "line_rows",
    "mean_curve",
    "point",
]

REWARD_NAMES = {"delta": "Δ reward", "omega": "Ω reward", "ei": "EI reward"}


@dataclass(frozen=True)
class Point:
    """A statistic of one column over the seeds of one line at one robot count."""

    robots: int
    mean: float
    se: float
    """Standard error of the mean, std(ddof=1) / sqrt(n); NaN when n < 2."""
    n: int
    """Seeds with a finished run."""
    values: tuple[float, ...]


def index_rows(rows: Iterable[dict]) -> dict[str, dict]:
    """Rows by run id."""
    return {row["run_id"]: row for row in rows}


def point(robots: int, values: Sequence[float]) -> Point:
    """Mean and standard error of `values`."""
    data = np.asarray(values, dtype=float)
    n = int(data.size)
    mean = float(data.mean()) if n else math.nan
    se = float(data.std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan
    return Point(robots, mean, se, n, tuple(float(v) for v in data))


def line_rows(
    experiment: Experiment,
    line: Line,
    arena: str,
    robots: int,
    rows: dict[str, dict],
    reading: Reading | None = None,
) -> list[dict]:
    """The finished rows of `line` at one arena and robot count under `reading`, by seed.

    A non-learning run missing from `rows` is looked up under its id of the
    protocol before the warm-up (`RunSpec.legacy_id`), so older stores still
    report; `legacy_rows` counts such rows."""
    found = []
    for run in runs_of_line(experiment, line, arena, robots, reading):
        key = run.run_id if run.run_id in rows else run.legacy_id
        if key in rows:
            found.append(rows[key])
    return found


def legacy_rows(experiment: Experiment, rows: dict[str, dict]) -> int:
    """How many of the experiment's runs are found only as rows without a warm-up."""
    runs = expand(experiment)
    return sum(run.run_id not in rows and run.legacy_id in rows for run in runs)


def line_points(
    experiment: Experiment,
    line: Line,
    arena: str,
    rows: dict[str, dict],
    column: str = "pucks",
    reading: Reading | None = None,
) -> list[Point]:
    """One `Point` per robot count of the sweep that has at least one finished run
    with a value in `column` (null values, e.g. an old store's, are left out)."""
    points = []
    for robots in experiment.sweep.robots:
        found = line_rows(experiment, line, arena, robots, rows, reading)
        values = [row[column] for row in found if row.get(column) is not None]
        if values:
            points.append(point(robots, values))
    return points


def all_lines(experiment: Experiment) -> list[Line]:
    """Every distinct line of every comparison (first occurrence kept)."""
    seen: dict[tuple, Line] = {}
    for comparison in experiment.comparisons:
        for line in lines_of(experiment, comparison):
            key = (line.method, line.reward, line.actions, line.robot)
            seen.setdefault(key, line)
    return list(seen.values())


def label_of(line: Line, with_reward: bool = False, with_actions: bool = False) -> str:
    """A legend label: the method's name, with reward / actions / variant if asked."""
    parts = [registry.label(line.method)]
    extras = []
    if with_reward and line.learns:
        extras.append(REWARD_NAMES.get(line.reward, line.reward))
    if with_actions and line.learns and registry.get(line.method).action_space == "vectorial":
        extras.append(f"{line.actions} actions")
    if line.variant:
        extras.append(line.variant)
    return parts[0] + (f" ({', '.join(extras)})" if extras else "")


def mean_curve(
    experiment: Experiment,
    line: Line,
    arena: str,
    robots: int,
    rows: dict[str, dict],
    reading: Reading | None = None,
) -> tuple[np.ndarray, np.ndarray, int]:
    """Mean and standard error over seeds of the learning curve (pucks per window).

    Returns (mean (W,), se (W,), seeds); W is the shortest curve among the seeds.
    """
    found = line_rows(experiment, line, arena, robots, rows, reading)
    curves = [row["curve"] for row in found if row["curve"]]
    if not curves:
        return np.zeros(0), np.zeros(0), 0
    width = min(len(c) for c in curves)
    data = np.asarray([c[:width] for c in curves], dtype=float)
    se = data.std(axis=0, ddof=1) / math.sqrt(len(curves)) if len(curves) > 1 else data[0] * 0
    return data.mean(axis=0), se, len(curves)


def convergence_hours(curve: np.ndarray, window_hours: float, fraction: float = 0.9) -> float:
    """When the learning curve reaches its plateau, in simulated hours.

    The plateau is the mean of the curve's last quarter. The curve has
    converged at the first window from which the running mean of three
    windows stays within 1 - `fraction` (10 %) of the plateau, above or below
    (learning can also make a method worse). NaN for a curve shorter than
    four windows; infinity when the curve is still moving at its end.
    """
    values = np.asarray(curve, dtype=float)
    if values.size < 4:
        return math.nan
    plateau = values[-max(1, values.size // 4) :].mean()
    smooth = np.convolve(values, np.ones(3) / 3.0, mode="valid")
    below = np.flatnonzero(np.abs(smooth - plateau) > (1.0 - fraction) * abs(plateau))
    start = 0 if below.size == 0 else int(below[-1]) + 1
    if start >= smooth.size:
        return math.inf
    # smooth[i] averages windows i..i+2; converged once the whole window ends.
    return (start + 3) * window_hours
