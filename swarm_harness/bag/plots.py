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

from swarm_harness.bag.reader import Run

DIRECTIONS = [f"{45 * j}°" for j in range(8)]


RATE_WINDOW = 60.0  # s of simulated time for the delivery rate
STAGE_WINDOW = 20  # stages per robot in the rolling mean of rewards


def rolling_mean(values: np.ndarray, window: int) -> np.ndarray:
    """Mean of the last `window` values at each position (fewer at the start)."""
    values = np.asarray(values, dtype=float)
    if not len(values):
        return values
    sums = np.cumsum(np.concatenate([[0.0], values]))
    ends = np.arange(1, len(values) + 1)
    starts = np.maximum(ends - window, 0)
    return (sums[ends] - sums[starts]) / (ends - starts)


def robot_colours(robots: int) -> list:
    """One colour per robot, distinguishable at 36 robots (a perceptual colour map)."""
    return [plt.cm.turbo(0.05 + 0.9 * i / max(robots - 1, 1)) for i in range(robots)]


def pucks_over_time(run: Run, path: Path) -> Path:
    """Pucks delivered (all robots) against simulated time, and the rate per minute."""
    fig, ax = plt.subplots(figsize=(7, 4))
    time = run.ticks * run.dt + run.dt  # events are stamped at the end of their tick
    ax.step(time, run.delivered_total, where="post", label="pucks delivered (total)")
    ax.set(xlabel="simulated time (s)", ylabel="pucks delivered", title="Pucks over time")
    ax.grid(alpha=0.3)
    if len(time) > 1:
        window = max(1, round(RATE_WINDOW / run.dt))
        total = np.nan_to_num(run.delivered_total.astype(float))
        earlier = np.concatenate([np.zeros(window), total])[: len(total)]
        span = np.minimum(np.arange(1, len(total) + 1), window) * run.dt
        rate = ax.twinx()
        rate.plot(time, (total - earlier) / span * 60.0, color="tab:orange", lw=1,
                  label=f"rate over the last {RATE_WINDOW:.0f} s")  # fmt: skip
        rate.set_ylabel("pucks per minute", color="tab:orange")
        lines = ax.get_lines()[:1] + rate.get_lines()
        ax.legend(lines, [line.get_label() for line in lines], fontsize=8, loc="upper left")
    return _save(fig, path)


def rewards_and_stages(run: Run, path: Path) -> Path:
    """Per robot: the stage rewards over time, and the stage durations C and P."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 7))
    robots = sorted(run.decisions)
    colours = robot_colours(len(robots))
    times, rewards = [], []
    for colour, robot in zip(colours, robots, strict=True):
        d = run.decisions[robot]
        ok = d.previous_valid
        t, r = d.tick[ok] * run.dt, d.previous_reward[ok].astype(float)
        times.append(t)
        rewards.append(r)
        top.plot(t, r, ".", ms=2, color=colour, alpha=0.25)
        top.plot(
            t, rolling_mean(r, STAGE_WINDOW), "-", lw=0.8, color=colour, label=f"robot {robot}"
        )
    if robots:
        t, r = np.concatenate(times), np.concatenate(rewards)
        order = np.argsort(t, kind="stable")
        window = STAGE_WINDOW * len(robots)
        top.plot(t[order], rolling_mean(r[order], window), "k-", lw=2,
                 label=f"all robots (last {window} stages)")  # fmt: skip
    title = f"Stage rewards: points, and per robot the mean of its last {STAGE_WINDOW}"
    top.set(xlabel="simulated time (s)", ylabel="stage reward (s)", title=title)
    if 0 < len(robots) <= 12:
        top.legend(fontsize=7, ncol=4)
    elif robots:
        top.legend(handles=top.get_lines()[-1:], fontsize=7)
        mappable = plt.cm.ScalarMappable(cmap="turbo", norm=plt.Normalize(0, len(robots) - 1))
        fig.colorbar(mappable, ax=top, label="robot")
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
    bottom.bar(x - width / 2, c, width, label="collision time C", color="tab:red")
    bottom.bar(x + width / 2, p, width, label="productive time P", color="tab:blue")
    step = max(1, len(robots) // 18)  # legible labels at 36 robots
    bottom.set_xticks(x[::step], [str(r) for r in robots][::step])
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
