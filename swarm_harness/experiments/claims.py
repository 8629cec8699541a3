"""The paper's seven claims (SPEC.md, "What the paper reports"), checked on the results.

Each claim is a set of named tests at the points it covers (see
`swarm_harness.experiments.verdicts` for how tests become a verdict): one-sided
Welch t-tests for "ahead", TOST equivalence tests (margin 15 % of the
reference mean) for "about the same", Holm-corrected over each claim's
points at alpha = 0.05.
"""

from __future__ import annotations

from collections.abc import Callable
from itertools import combinations

from swarm_harness.experiments.schema import Experiment, Reading
from swarm_harness.experiments.stats import ALPHA, MARGIN, greater
from swarm_harness.experiments.verdicts import (
    HEAD_TO_HEAD,
    Check,
    ClaimResult,
    Data,
    ahead,
    combine,
    fmt,
    judge,
    same,
    table,
    tally,
    worst,
)
from swarm_rl import registry

__all__ = ["ALPHA", "MARGIN", "ClaimResult", "check_claims"]

TESTS = (
    f"Holm-corrected over the points, alpha = {ALPHA}; equivalence margin "
    f"{MARGIN:.0%} of the reference mean."
)


def _methods_body(data: Data, arena: str, counts: list[int], status, extra) -> list[list[str]]:
    series = {m: data.get(arena=arena, method=m) for m in HEAD_TO_HEAD}
    return [
        [str(n)]
        + [fmt(series[m].get(n)) for m in HEAD_TO_HEAD]
        + extra(n)
        + [status.get(str(n), "–")]
        for n in counts
    ]


def claim1(data: Data) -> ClaimResult:
    counts = [n for n in data.robots if n <= 12]
    series = [data.get(m, "arena1") for m in HEAD_TO_HEAD]
    checks, spreads = [], {}
    for n in counts:
        points = [s[n] for s in series if n in s]
        if len(points) < len(HEAD_TO_HEAD):
            continue
        reference = sum(p.mean for p in points) / len(points)
        spreads[n] = (max(p.mean for p in points) - min(p.mean for p in points)) / max(
            1e-9, reference
        )
        checks += [same(str(n), a, b, reference) for a, b in combinations(points, 2)]
    verdict, status, p_for = judge(checks)
    spread = ", ".join(f"{n}: {100 * v:.0f} %" for n, v in spreads.items())
    body = _methods_body(
        data, "arena1", [n for n in counts if n in spreads], status,
        lambda n: [f"{100 * spreads[n]:.0f} %", worst(p_for, checks, str(n))],
    )  # fmt: skip
    header = ["robots", *(registry.label(m) for m in HEAD_TO_HEAD), "spread", "max p", "point"]
    return ClaimResult(
        1,
        "Arena 1, up to 12 robots: all methods about the same.",
        "At each robot count <= 12 every pair of the five methods equivalent (TOST, margin "
        f"{MARGIN:.0%} of the five methods' mean); " + TESTS,
        verdict,
        f"{tally(status)} points; spread (max - min) / mean: {spread or 'no data'}",
        table(header, body),
        f"spread {spread}" if spread else "",
    )


def claim2(data: Data) -> ClaimResult:
    counts = [n for n in data.robots if n >= 28]
    r = data.get("r_learning", "arena1")
    others = [data.get(m, "arena1") for m in HEAD_TO_HEAD if m != "r_learning"]
    checks, gaps = [], {}
    for n in counts:
        if n not in r or any(n not in s for s in others):
            continue
        checks += [ahead(str(n), r[n], s[n]) for s in others]
        gaps[n] = r[n].mean - max(s[n].mean for s in others)
    verdict, status, p_for = judge(checks)
    gap = ", ".join(f"{n}: {v:+.0f}" for n, v in gaps.items())
    body = _methods_body(
        data, "arena1", list(gaps), status,
        lambda n: [f"{gaps[n]:+.1f}", worst(p_for, checks, str(n))],
    )  # fmt: skip
    header = ["robots", *(registry.label(m) for m in HEAD_TO_HEAD), "R - best", "max p", "point"]
    return ClaimResult(
        2,
        "Arena 1, 28 robots and more: R-learning ahead.",
        "At each robot count >= 28 R-learning ahead of each other method (one-sided Welch "
        "t-test); " + TESTS,
        verdict,
        f"{tally(status)} points; R-learning minus the best other: {gap or 'no data'}",
        table(header, body),
        f"R - best {gap}" if gap else "",
    )


def _pairwise(data: Data, pairs, test, reference) -> tuple[list[Check], list[tuple]]:
    """Checks of (label, a-series, b-series) pairs at every robot count both have."""
    checks, found = [], []
    for label, a, b in pairs:
        for n in data.robots:
            if n in a and n in b:
                point = f"{label}, {n}"
                checks.append(test(point, a[n], b[n], reference(a[n], b[n])))
                found.append((point, label, n, a[n], b[n]))
    return checks, found


def _pair_table(found, status, p_for, checks, names: tuple[str, str], ratio=False) -> str:
    body = []
    for point, label, n, a, b in found:
        diff = a.mean / b.mean if ratio and b.mean else (a.mean - b.mean) / max(1e-9, b.mean)
        shown = f"{diff:.2f}" if ratio else f"{100 * diff:+.0f} %"
        body.append(
            [label, str(n), fmt(a), fmt(b), shown, worst(p_for, checks, point), status[point]]
        )
    header = ["where", "robots", *names, "ratio" if ratio else "difference", "max p", "point"]
    return table(header, body)


def _range(found, ratio=False) -> str:
    values = [
        a.mean / b.mean if ratio else (a.mean - b.mean) / b.mean for *_, a, b in found if b.mean
    ]
    if not values:
        return ""
    if ratio:
        return f"ratio {min(values):.2f}..{max(values):.2f}"
    return f"{100 * min(values):+.0f}..{100 * max(values):+.0f} %"


def claim3(data: Data) -> ClaimResult:
    pairs = [
        (a, data.get("modular", a), data.get("dynamic_window", a)) for a in ("arena1", "arena2")
    ]
    checks, found = _pairwise(data, pairs, same, lambda a, b: b.mean)
    verdict, status, p_for = judge(checks)
    return ClaimResult(
        3,
        "Modular about equal to dynamic window (arenas 1 and 2).",
        "At each arena (1, 2) and robot count modular equivalent to dynamic window (TOST, "
        f"margin {MARGIN:.0%} of dynamic window's mean); " + TESTS,
        verdict,
        f"{tally(status)} points; modular vs dynamic window {_range(found)}",
        _pair_table(found, status, p_for, checks, ("Modular", "Dynamic window")),
        _range(found),
    )


def _ahead_test(point, a, b, _reference) -> Check:
    return ahead(point, a, b)


def claim4(data: Data) -> ClaimResult:
    pairs = [
        (registry.label(m), data.get(m, "arena1"), data.get(m, "arena2")) for m in HEAD_TO_HEAD
    ]
    checks, found = _pairwise(data, pairs, _ahead_test, lambda a, b: 0.0)
    verdict, status, p_for = judge(checks)
    ratios = _range(found, ratio=True)
    return ClaimResult(
        4,
        "Arena 2 is harder: up to 2.5 times fewer pucks than arena 1.",
        "For each method and robot count arena 1 ahead of arena 2 (one-sided Welch t-test); "
        "the arena 1 / arena 2 ratios are shown (paper: up to 2.5); " + TESTS,
        verdict,
        f"{tally(status)} points; arena 1 / arena 2 {ratios}",
        _pair_table(found, status, p_for, checks, ("arena 1", "arena 2"), ratio=True),
        ratios,
    )


def _parts(number, claim, rule, parts) -> ClaimResult:
    """A claim of several parts: (name, checks, found, names, ratio) each."""
    verdicts, summaries, tables, keys = [], [], [], []
    for name, checks, found, names, ratio in parts:
        verdict, status, p_for = judge(checks)
        verdicts.append(verdict)
        summaries.append(f"{name}: {verdict} ({tally(status)})")
        keys.append(f"{name} {verdict}")
        if found:
            tables.append(
                f"*{name}*\n\n" + _pair_table(found, status, p_for, checks, names, ratio)
            )
    return ClaimResult(
        number, claim, rule, combine(verdicts), "; ".join(summaries), "\n\n".join(tables),
        "; ".join(keys),
    )  # fmt: skip


def claim5(data: Data) -> ClaimResult:
    easier = [
        (registry.label(m), data.get(m, "arena3"), data.get(m, "arena1")) for m in HEAD_TO_HEAD
    ]
    m3, r3, d3 = (data.get(m, "arena3") for m in ("modular", "random", "dynamic_window"))
    parts = [
        _part(data, "arena 3 > arena 1", easier, _ahead_test, ("arena 3", "arena 1"), True),
        _part(data, "modular > random", [("arena3", m3, r3)], _ahead_test, ("Modular", "Random")),
        _part(
            data, "dynamic window > modular", [("arena3", d3, m3)], _ahead_test,
            ("Dynamic window", "Modular"),
        ),
    ]  # fmt: skip
    return _parts(
        5,
        "Arena 3 is easier than arena 1; there modular beats random, not dynamic window.",
        "Three parts, each by one-sided Welch t-tests at each robot count: arena 3 ahead of "
        "arena 1 (each method); in arena 3 modular ahead of random; in arena 3 dynamic window "
        "ahead of modular. " + TESTS,
        parts,
    )


def _part(data: Data, name: str, pairs, test, names, ratio: bool = False) -> tuple:
    """One part of a claim: (name, checks, found, names, ratio); the second series of
    each pair is the reference of `test`'s margin."""
    return (name, *_pairwise(data, pairs, test, lambda a, b: b.mean), names, ratio)


def _falls(point, omega, delta, reference) -> Check:
    """Omega more than the margin below delta, and its opposite."""
    margin = MARGIN * abs(reference)
    return Check(
        point,
        greater(delta.values, omega.values, margin),
        greater(omega.values, delta.values, -margin),
    )


def claim6(data: Data) -> ClaimResult:
    arenas = data.experiment.sweep.arenas
    series = {
        m: [(a, data.get(m, a, "omega"), data.get(m, a, "delta")) for a in arenas]
        for m in ("modular", "r_learning")
    }
    names = ("omega", "delta")
    parts = [
        _part(data, "modular keeps", series["modular"], same, names, True),
        _part(data, "R-learning falls", series["r_learning"], _falls, names, True),
    ]
    return _parts(
        6,
        "With omega instead of delta, modular keeps its performance; R-learning falls sharply.",
        "Two parts at each arena and robot count: modular with omega equivalent to modular with "
        f"delta (TOST); R-learning with omega more than {MARGIN:.0%} of its delta mean below "
        "it (one-sided Welch t-test, shifted by the margin). " + TESTS,
        parts,
    )


def claim7(data: Data) -> ClaimResult:
    arenas = data.experiment.sweep.arenas
    pairs = [(a, data.get("r_learning", a), data.get("r_learning_algorithmic", a)) for a in arenas]
    checks, found = _pairwise(data, pairs, _ahead_test, lambda a, b: 0.0)
    verdict, status, p_for = judge(checks)
    return ClaimResult(
        7,
        "Vectorial actions beat algorithmic ones.",
        "At each arena and robot count R-learning with vectorial actions ahead of R-learning "
        "with algorithmic actions (Repel, Dynamic Window, Aggression; one-sided Welch t-test); "
        + TESTS,
        verdict,
        f"{tally(status)} points; vectorial vs algorithmic {_range(found)}",
        _pair_table(found, status, p_for, checks, ("vectorial", "algorithmic")),
        _range(found),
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


def check_claims(
    experiment: Experiment, rows: dict, reading: Reading | None = None
) -> list[ClaimResult]:
    """Every claim, checked on `rows` (the store's rows by run id) under `reading`
    (None: the experiment's first reading)."""
    data = Data(experiment, rows, reading)
    results = [claim(data) for claim in CLAIMS]
    return [
        ClaimResult(r.number, r.claim, r.rule, r.verdict, "the runs it needs are missing", "", "")
        if r.verdict == "not run"
        else r
        for r in results
    ]
