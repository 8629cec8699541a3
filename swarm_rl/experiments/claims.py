"""The paper's seven claims (SPEC.md, "What the paper reports"), checked on the results.

The paper's plots carry no numbers, so each claim is turned into a rule on
the means over seeds, stated in the report next to its verdict. "About the
same" means within `SAME` (15 %) of each other. A verdict is "agrees" when the
rule holds at every robot count (and arena) it covers, "partly" when it
holds at at least half of them, "disagrees" otherwise, and "not run" when
the runs it needs are missing. Differences smaller than two standard errors
are flagged in the tables: with few seeds they are within noise.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

from swarm_rl.experiments.analysis import METHOD_NAMES, Point, all_lines, line_points
from swarm_rl.experiments.schema import Experiment

__all__ = ["SAME", "ClaimResult", "check_claims"]

SAME = 0.15
"""Relative difference below which two means count as "about the same"."""
HEAD_TO_HEAD = ("modular", "random", "dynamic_window", "r_learning", "q_learning_ct")


@dataclass(frozen=True)
class ClaimResult:
    """One claim: its text, the rule used, the verdict and a markdown table of numbers."""

    number: int
    claim: str
    rule: str
    verdict: str
    summary: str
    table: str


class Data:
    """Means per (method, reward, actions, arena) -> {robots: Point}, default variants only."""

    def __init__(self, experiment: Experiment, rows: dict) -> None:
        self.experiment = experiment
        self.rows = rows
        self.lines = {
            (line.method, line.reward, line.actions): line
            for line in all_lines(experiment)
            if line.robot == tuple(sorted(experiment.robot.items())) or not line.learns
        }

    def get(self, method: str, arena: str, reward: str = "delta") -> dict[int, Point]:
        """Points of a method (learning methods: `reward`, their own action space)."""
        learns = method not in ("random", "dynamic_window")
        actions = "algorithmic" if method == "r_learning_algorithmic" else "vectorial"
        key = (method, reward, actions) if learns else (method, "none", "none")
        line = self.lines.get(key)
        if line is None or arena not in self.experiment.sweep.arenas:
            return {}
        return {p.robots: p for p in line_points(self.experiment, line, arena, self.rows)}


def _verdict(held: int, total: int) -> str:
    if total == 0:
        return "not run"
    if held == total:
        return "agrees"
    return "partly" if 2 * held >= total else "disagrees"


def _fmt(p: Point | None) -> str:
    if p is None:
        return "–"
    se = "" if math.isnan(p.se) else f" ± {p.se:.1f}"
    return f"{p.mean:.1f}{se}"


def _noise(a: Point, b: Point) -> str:
    """A note when |a - b| is under two combined standard errors, or they are unknown."""
    if math.isnan(a.se) or math.isnan(b.se):
        return " (one seed: no SE)"
    return " (within noise)" if abs(a.mean - b.mean) < 2.0 * math.hypot(a.se, b.se) else ""


def _table(header: list[str], body: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in body]
    return "\n".join(lines)


def _methods_table(data: Data, arena: str, counts: list[int], methods=HEAD_TO_HEAD) -> str:
    series = {m: data.get(m, arena) for m in methods}
    body = [[str(n)] + [_fmt(series[m].get(n)) for m in methods] for n in counts]
    return _table(["robots"] + [METHOD_NAMES[m] for m in methods], body)


def claim1(data: Data) -> ClaimResult:
    counts = [n for n in data.experiment.sweep.robots if n <= 12]
    series = [data.get(m, "arena1") for m in HEAD_TO_HEAD]
    held = total = 0
    spreads = []
    for n in counts:
        means = [s[n].mean for s in series if n in s]
        if len(means) < len(HEAD_TO_HEAD):
            continue
        total += 1
        spread = (max(means) - min(means)) / max(1e-9, sum(means) / len(means))
        spreads.append(f"{n}: {100 * spread:.0f} %")
        held += spread <= SAME
    return ClaimResult(
        1,
        "Arena 1, up to 12 robots: all methods about the same.",
        f"(max - min) / mean of the five methods' means <= {SAME:.0%} at each robot count <= 12.",
        _verdict(held, total),
        "spread " + ", ".join(spreads) if spreads else "no data",
        _methods_table(data, "arena1", counts),
    )


def claim2(data: Data) -> ClaimResult:
    counts = [n for n in data.experiment.sweep.robots if n >= 28]
    r = data.get("r_learning", "arena1")
    others = [data.get(m, "arena1") for m in HEAD_TO_HEAD if m != "r_learning"]
    held = total = 0
    notes = []
    for n in counts:
        if n not in r or any(n not in s for s in others):
            continue
        total += 1
        best = max((s[n] for s in others), key=lambda p: p.mean)
        ahead = r[n].mean > best.mean
        held += ahead
        noise = _noise(r[n], best)
        notes.append(f"{n}: {r[n].mean - best.mean:+.1f}{noise}")
    return ClaimResult(
        2,
        "Arena 1, 28 robots and more: R-learning ahead.",
        "R-learning's mean above every other method's at each robot count >= 28.",
        _verdict(held, total),
        "R-learning minus the best other: " + ", ".join(notes) if notes else "no data",
        _methods_table(data, "arena1", counts),
    )


def claim3(data: Data) -> ClaimResult:
    held = total = 0
    body = []
    for arena in ("arena1", "arena2"):
        m, d = data.get("modular", arena), data.get("dynamic_window", arena)
        for n in data.experiment.sweep.robots:
            if n in m and n in d:
                total += 1
                gap = (m[n].mean - d[n].mean) / max(1e-9, d[n].mean)
                held += abs(gap) <= SAME
                body.append([arena, str(n), _fmt(m[n]), _fmt(d[n]), f"{100 * gap:+.0f} %"])
    return ClaimResult(
        3,
        "Modular about equal to dynamic window (arenas 1 and 2).",
        f"|modular - dynamic window| / dynamic window <= {SAME:.0%} at each arena and count.",
        _verdict(held, total),
        f"within {SAME:.0%} at {held} of {total} points",
        _table(["arena", "robots", "Modular", "Dynamic window", "difference"], body),
    )


def claim4(data: Data) -> ClaimResult:
    held = total = 0
    ratios, body = [], []
    for method in HEAD_TO_HEAD:
        a1, a2 = data.get(method, "arena1"), data.get(method, "arena2")
        for n in data.experiment.sweep.robots:
            if n in a1 and n in a2:
                total += 1
                held += a2[n].mean < a1[n].mean
                ratio = a1[n].mean / a2[n].mean if a2[n].mean > 0 else math.inf
                ratios.append(ratio)
                body.append(
                    [METHOD_NAMES[method], str(n), _fmt(a1[n]), _fmt(a2[n]), f"{ratio:.2f}"]
                )
    top = f"largest arena 1 / arena 2 ratio {max(ratios):.2f} (paper: up to 2.5)" if ratios else ""
    return ClaimResult(
        4,
        "Arena 2 is harder: up to 2.5 times fewer pucks than arena 1.",
        "Arena 2's mean below arena 1's for each method and count; the largest ratio is shown.",
        _verdict(held, total),
        f"fewer in arena 2 at {held} of {total} points; {top}",
        _table(["method", "robots", "arena 1", "arena 2", "arena 1 / arena 2"], body),
    )


def claim5(data: Data) -> ClaimResult:
    easier = beats_random = below_dw = 0
    easier_n = points = 0
    body = []
    for n in data.experiment.sweep.robots:
        m3, r3, d3 = (
            data.get(x, "arena3").get(n) for x in ("modular", "random", "dynamic_window")
        )
        for method in HEAD_TO_HEAD:
            a1, a3 = data.get(method, "arena1").get(n), data.get(method, "arena3").get(n)
            if a1 and a3:
                easier_n += 1
                easier += a3.mean > a1.mean
        if m3 and r3 and d3:
            points += 1
            beats_random += m3.mean > r3.mean
            below_dw += m3.mean < d3.mean
            body.append([str(n), _fmt(m3), _fmt(r3), _fmt(d3)])
    parts = [
        _verdict(easier, easier_n),
        _verdict(beats_random, points),
        _verdict(below_dw, points),
    ]
    verdict = (
        "not run"
        if "not run" in parts
        else (
            "agrees"
            if all(p == "agrees" for p in parts)
            else "disagrees"
            if all(p == "disagrees" for p in parts)
            else "partly"
        )
    )
    return ClaimResult(
        5,
        "Arena 3 is easier than arena 1; there modular beats random, not dynamic window.",
        "Three parts: arena 3's mean above arena 1's (each method and count); in arena 3 "
        "modular above random; in arena 3 modular below dynamic window (each count).",
        verdict,
        f"arena 3 > arena 1 at {easier} of {easier_n}; modular > random at {beats_random} "
        f"of {points}; modular < dynamic window at {below_dw} of {points}",
        _table(
            ["robots", "Modular (arena 3)", "Random (arena 3)", "Dynamic window (arena 3)"], body
        ),
    )


def claim6(data: Data) -> ClaimResult:
    body = []
    ratio: dict[str, list[float]] = {"modular": [], "r_learning": []}
    for method in ratio:
        for arena in data.experiment.sweep.arenas:
            d, o = data.get(method, arena, "delta"), data.get(method, arena, "omega")
            for n in data.experiment.sweep.robots:
                if n in d and n in o and d[n].mean > 0:
                    ratio[method].append(o[n].mean / d[n].mean)
                    body.append(
                        [
                            METHOD_NAMES[method],
                            arena,
                            str(n),
                            _fmt(d[n]),
                            _fmt(o[n]),
                            f"{o[n].mean / d[n].mean:.2f}",
                        ]
                    )
    mean = {k: sum(v) / len(v) for k, v in ratio.items() if v}
    if len(mean) < 2:
        verdict, summary = "not run", "no data"
    else:
        keeps = mean["modular"] >= 1 - SAME
        falls = mean["r_learning"] < 1 - SAME
        verdict = "agrees" if keeps and falls else "partly" if keeps or falls else "disagrees"
        summary = (
            f"mean omega / delta ratio: modular {mean['modular']:.2f}, "
            f"R-learning {mean['r_learning']:.2f}"
        )
    return ClaimResult(
        6,
        "With omega instead of delta, modular keeps its performance; R-learning falls sharply.",
        f"Mean over arenas and counts of omega / delta: modular's >= {1 - SAME:.2f} and "
        f"R-learning's < {1 - SAME:.2f}.",
        verdict,
        summary,
        _table(["method", "arena", "robots", "delta", "omega", "omega / delta"], body),
    )


def claim7(data: Data) -> ClaimResult:
    held = total = 0
    body = []
    for arena in data.experiment.sweep.arenas:
        v, a = data.get("r_learning", arena), data.get("r_learning_algorithmic", arena)
        for n in data.experiment.sweep.robots:
            if n in v and n in a:
                total += 1
                held += v[n].mean > a[n].mean
                noise = _noise(v[n], a[n])
                body.append(
                    [arena, str(n), _fmt(v[n]), _fmt(a[n]), f"{v[n].mean - a[n].mean:+.1f}{noise}"]
                )
    return ClaimResult(
        7,
        "Vectorial actions beat algorithmic ones.",
        "R-learning with vectorial actions above R-learning with algorithmic actions "
        "(Repel, Dynamic Window, Aggression) at each arena and count.",
        _verdict(held, total),
        f"vectorial ahead at {held} of {total} points",
        _table(["arena", "robots", "vectorial", "algorithmic", "difference"], body),
    )


CLAIMS: tuple[Callable[[Data], ClaimResult], ...] = (
    claim1,
    claim2,
    claim3,
    claim4,
    claim5,
    claim6,
    claim7,
)


def check_claims(experiment: Experiment, rows: dict) -> list[ClaimResult]:
    """Every claim, checked on `rows` (the store's rows by run id)."""
    data = Data(experiment, rows)
    results = [claim(data) for claim in CLAIMS]
    return [
        replace(r, summary="the runs this claim needs are missing")
        if r.verdict == "not run"
        else r
        for r in results
    ]
