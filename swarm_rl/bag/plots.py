"""Figures of a recorded run: pucks over time, rewards and stage durations, the learners' votes.

Each function takes a `Run` and a matplotlib figure-free output path and
writes one PNG; `all_plots` writes them all into a directory.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; never a window
import matplotlib.pyplot as plt
import numpy as np

from swarm_rl.bag.reader import Run

DIRECTIONS = [f"{45 * j}°" for j in range(8)]


def pucks_over_time(run: Run, path: Path) -> Path:
    """Pucks delivered (all robots) against simulated time."""
    fig, ax = plt.subplots(figsize=(7, 4))
    time = run.ticks * run.dt + run.dt  # events are stamped at the end of their tick
    ax.step(time, run.delivered_total, where="post")
    for tick, _ in run.deliveries:
        ax.axvline((tick + 1) * run.dt, color="0.85", lw=0.5, zorder=0)
    ax.set(xlabel="simulated time (s)", ylabel="pucks delivered", title="Pucks over time")
    ax.grid(alpha=0.3)
    return _save(fig, path)


def rewards_and_stages(run: Run, path: Path) -> Path:
    """Per robot: the stage rewards over time, and the stage durations C and P."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 7))
    robots = sorted(run.decisions)
    for robot in robots:
        d = run.decisions[robot]
        ok = d.previous_valid
        top.plot(d.tick[ok] * run.dt, d.previous_reward[ok], ".", ms=3, label=f"robot {robot}")
    top.set(xlabel="simulated time (s)", ylabel="reward of the finished stage",
            title="Stage rewards per robot")  # fmt: skip
    if 0 < len(robots) <= 12:
        top.legend(fontsize=7, ncol=4)
    width = 0.4
    x = np.arange(len(robots))
    c = [
        _mean(run.decisions[r].previous_collision_time, run.decisions[r].previous_valid)
        for r in robots
    ]
    p = [
        _mean(run.decisions[r].previous_productive_time, run.decisions[r].previous_valid)
        for r in robots
    ]
    bottom.bar(x - width / 2, c, width, label="collision time C")
    bottom.bar(x + width / 2, p, width, label="productive time P")
    bottom.set_xticks(x, [str(r) for r in robots])
    bottom.set(xlabel="robot", ylabel="mean per stage (s)", title="Stage durations")
    bottom.legend(fontsize=8)
    return _save(fig, path)


def _mean(values: np.ndarray, valid: np.ndarray) -> float:
    return float(values[valid].mean()) if valid.any() else np.nan


def vote_counts(run: Run) -> np.ndarray:
    """(8 learners, 8 directions) how often learner i voted for direction j, all robots.

    Only the votes of learners whose sensor saw a robot count: a clear
    sensor's learner always recommends its own direction (paper Section 4.1),
    which would swamp the learned votes on the diagonal.
    """
    counts = np.zeros((8, 8), dtype=np.int64)
    for d in run.decisions.values():
        if d.votes.shape[1] == 8:
            for sensor in range(8):
                learned = d.votes[d.sensor_state[:, sensor] > 0, sensor]
                counts[sensor] += np.bincount(learned, minlength=8)[:8]
    return counts


def votes(run: Run, path: Path) -> Path:
    """Heat map of the learners' votes (modular), or of the chosen actions (other methods)."""
    counts = vote_counts(run)
    fig, ax = plt.subplots(figsize=(6, 5))
    if counts.any():
        image = ax.imshow(counts, cmap="viridis")
        ax.set_yticks(range(8), [f"sensor {i} ({45 * i}°)" for i in range(8)])
        ax.set(title="Votes of the learners whose sensor saw a robot")
    else:
        actions = np.zeros((max(run.decisions, default=-1) + 1, 8), dtype=np.int64)
        for robot, d in run.decisions.items():
            actions[robot] = np.bincount(d.action, minlength=8)[:8]
        image = ax.imshow(actions, cmap="viridis", aspect="auto")
        ax.set(ylabel="robot", title="Chosen actions per robot (no per-sensor votes)")
    ax.set_xticks(range(8), DIRECTIONS)
    ax.set_xlabel("direction (from the heading)")
    fig.colorbar(image, ax=ax, label="stages")
    return _save(fig, path)


def all_plots(run: Run, directory: Path) -> list[Path]:
    """Every figure, as PNGs in `directory` (created)."""
    directory.mkdir(parents=True, exist_ok=True)
    return [
        pucks_over_time(run, directory / "pucks.png"),
        rewards_and_stages(run, directory / "stages.png"),
        votes(run, directory / "votes.png"),
    ]


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
