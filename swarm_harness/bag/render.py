"""Trajectories of a recorded run: a contact sheet (PNG) or an animation (GIF).

Each panel shows the arena at one moment: the walls and bases (from
``/world/markers``), the pucks of the nearest marker message, every robot
in the colour its LEDs show (searching or carrying a puck) with the trail of
its last few seconds, and a 10 cm scale bar; a legend names the colours.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch

from swarm_harness.bag.reader import BagError, Run

ROBOT_RADIUS = 0.0325  # m, the Krembot (drawing only)
SEARCHING, CARRYING = "tab:blue", "tab:green"  # the LED states a bag's observations show
SCALE_BAR = 0.1  # m


def legend_handles() -> list:
    """What the colours and marks of a panel mean."""
    return [
        Line2D([], [], marker="o", ls="", color=SEARCHING, ms=7, label="robot, LEDs: searching"),
        Line2D([], [], marker="o", ls="", color=CARRYING, ms=7, label="robot, LEDs: carrying"),
        Line2D([], [], marker="o", ls="", color="orchid", ms=4, label="puck"),
        Patch(color="gold", alpha=0.5, label="base"),
        Line2D([], [], color="0.6", lw=0.8, label="trail"),
        Line2D([], [], color="k", lw=2.5, label=f"{SCALE_BAR * 100:.0f} cm"),
    ]


def _scale_bar(ax, side: float) -> None:
    x0, y0 = 0.04 * side, 0.04 * side
    ax.plot([x0, x0 + SCALE_BAR], [y0, y0], "k-", lw=2.5, solid_capstyle="butt")
    ax.text(x0 + SCALE_BAR / 2, y0 + 0.015 * side, f"{SCALE_BAR * 100:.0f} cm",
            ha="center", va="bottom", fontsize=6)  # fmt: skip


def _pucks_at(run: Run, time: float) -> np.ndarray:
    if not run.pucks:
        return np.zeros((0, 2))
    times = np.array([t for t, _ in run.pucks])
    return run.pucks[int(np.argmin(np.abs(times - time)))][1]


def draw(ax, run: Run, tick: int, trail: float = 5.0) -> None:
    """Draw the arena at `tick` on `ax`, with `trail` simulated seconds of history."""
    side = run.side or float(np.nanmax(run.pose[..., :2])) + ROBOT_RADIUS
    ax.clear()
    ax.add_patch(plt.Rectangle((0, 0), side, side, fill=False, lw=1.5))
    for x, y, r in run.bases:
        ax.add_patch(Circle((x, y), r, color="gold", alpha=0.5))
    pucks = _pucks_at(run, tick * run.dt)
    if len(pucks):
        ax.plot(pucks[:, 0], pucks[:, 1], "o", color="orchid", ms=3)
    start = max(0, tick - round(trail / run.dt))
    for robot in range(run.robots):
        path = run.pose[start : tick + 1, robot]
        ax.plot(path[:, 0], path[:, 1], "-", lw=0.6, color="0.6")
        x, y, theta = run.pose[tick, robot]
        if np.isnan(x):
            continue
        colour = CARRYING if run.carrying[tick, robot] else SEARCHING
        ax.add_patch(Circle((x, y), ROBOT_RADIUS, color=colour))
        ax.plot([x, x + 1.5 * ROBOT_RADIUS * np.cos(theta)],
                [y, y + 1.5 * ROBOT_RADIUS * np.sin(theta)], "k-", lw=0.8)  # fmt: skip
    _scale_bar(ax, side)
    ax.set(xlim=(0, side), ylim=(0, side), aspect="equal", xticks=[], yticks=[])
    ax.set_title(f"t = {tick * run.dt:.1f} s", fontsize=8)


def contact_sheet(run: Run, path: Path, panels: int = 12) -> Path:
    """`panels` evenly spaced moments of the run in one PNG."""
    if not len(run.ticks):
        raise BagError(f"{run.path}: no observations recorded; nothing to draw")
    columns = min(4, panels)
    rows = -(-panels // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(3 * columns, 3 * rows))
    ticks = np.linspace(0, len(run.ticks) - 1, panels).round().astype(int)
    for ax, tick in zip(np.ravel(axes), ticks, strict=False):
        draw(ax, run, int(tick))
    for ax in np.ravel(axes)[len(ticks) :]:
        ax.axis("off")
    fig.legend(handles=legend_handles(), loc="lower center", ncol=6, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def animation(run: Run, path: Path, fps: int = 10, step: float = 1.0) -> Path:
    """A GIF of the run, one frame every `step` simulated seconds, at `fps` frames per second."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    if not len(run.ticks):
        raise BagError(f"{run.path}: no observations recorded; nothing to animate")
    every = max(1, round(step / run.dt))
    frames = list(range(0, len(run.ticks), every))
    fig, ax = plt.subplots(figsize=(4, 4.6))
    fig.legend(handles=legend_handles(), loc="lower center", ncol=3, fontsize=6, frameon=False)
    fig.subplots_adjust(bottom=0.14)
    anim = FuncAnimation(fig, lambda tick: draw(ax, run, tick), frames=frames)
    anim.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return path
