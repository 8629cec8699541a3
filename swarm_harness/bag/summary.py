"""The text summary of a recorded run: topics, counts, duration, pucks, stages per robot."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from swarm_harness.bag.reader import Run


def summary(run: Run) -> dict[str, Any]:
    """The summary's figures as plain values (JSON-ready)."""
    delivered = run.delivered_total[~np.isnan(run.delivered_total)]
    per_robot = np.zeros(run.robots, dtype=int)
    for _, robot in run.deliveries:
        if robot < run.robots:
            per_robot[robot] += 1
    missing_obs = int(np.isnan(run.pose[..., 0]).sum())
    stages = {}
    for robot in range(run.robots):
        d = run.decisions.get(robot)
        valid = d.previous_valid if d is not None else np.zeros(0, dtype=bool)
        stages[robot] = {
            "stages": 0 if d is None else len(d.stage),
            "restarts": 0 if d is None else int(np.count_nonzero(np.diff(d.stage) <= 0)),
            "mean_reward": _mean(d.previous_reward[valid]) if d is not None else math.nan,
            "mean_collision_time": _mean(d.previous_collision_time[valid])
            if d is not None
            else math.nan,
            "mean_productive_time": _mean(d.previous_productive_time[valid])
            if d is not None
            else math.nan,
            "delivered": int(per_robot[robot]),
        }
    return {
        "bag": str(run.path),
        "robots": run.robots,
        "ticks": len(run.ticks),
        "simulated_seconds": run.sim_duration,
        "wall_seconds": run.wall_duration,
        "delivered": int(delivered[-1]) if len(delivered) else 0,
        "missing_observations": missing_obs,
        "missing_event_ticks": int(np.isnan(run.delivered_total).sum()),
        "topics": {t: {"type": run.types[t], "count": n} for t, n in run.counts.items()},
        "stages": stages,
        "arena_status": run.status,
    }


def _mean(values: np.ndarray) -> float:
    return float(values.mean()) if len(values) else math.nan


def format_summary(figures: dict[str, Any]) -> str:
    """The summary as text for a terminal."""
    speed = (
        figures["simulated_seconds"] / figures["wall_seconds"] if figures["wall_seconds"] else 0
    )
    lines = [
        f"bag        {figures['bag']}",
        f"robots     {figures['robots']}",
        f"duration   {figures['simulated_seconds']:.1f} s simulated ({figures['ticks']} ticks) "
        f"in {figures['wall_seconds']:.1f} s of wall time ({speed:.1f}x real time)",
        f"delivered  {figures['delivered']} pucks",
    ]
    if figures["missing_observations"] or figures["missing_event_ticks"]:
        lines.append(
            f"missing    {figures['missing_observations']} observations, "
            f"{figures['missing_event_ticks']} event ticks not in the bag"
        )
    status = figures["arena_status"]
    if status:
        faults = status.get("faults") or {}
        text = ", ".join(f"{k} {v}" for k, v in faults.items()) or "none"
        lines.append(f"faults     {text} (arena counters)")
    lines.append("")
    lines.append(f"{'topic':32} {'type':34} {'messages':>9}")
    for topic, info in figures["topics"].items():
        lines.append(f"{topic:32} {info['type']:34} {info['count']:9d}")
    lines.append("")
    lines.append(
        f"{'robot':>5} {'stages':>7} {'restarts':>8} {'reward':>9} {'C (s)':>7} {'P (s)':>7} "
        f"{'pucks':>6}"
    )
    for robot, s in figures["stages"].items():
        lines.append(
            f"{robot:5d} {s['stages']:7d} {s['restarts']:8d} {s['mean_reward']:9.3f} "
            f"{s['mean_collision_time']:7.2f} {s['mean_productive_time']:7.2f} {s['delivered']:6d}"
        )
    return "\n".join(lines)
