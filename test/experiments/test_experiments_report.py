"""The claim checks, report and figures on synthetic result rows with known answers.

The rows are made up here (not simulated) so that each claim's verdict is
known in advance: first data shaped like the paper's description (every claim
agrees), then data that contradicts single claims.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from swarm_contracts.configio import ConfigError, with_overrides
from swarm_harness.experiments.analysis import index_rows
from swarm_harness.experiments.claims import check_claims
from swarm_harness.experiments.plots import plot_all
from swarm_harness.experiments.report import render_report
from swarm_harness.experiments.schema import load_experiment
from swarm_harness.experiments.sweep import RunSpec, expand

PAPER = Path(__file__).resolve().parents[2] / "config" / "experiments" / "paper.yaml"
BASE = {"arena1": 100.0, "arena2": 50.0, "arena3": 130.0}


def paper_like(run: RunSpec) -> float:
    """Mean pucks of a run in a world that behaves as the paper says."""
    factor = {"random": 0.95, "dynamic_window": 1.0, "modular": 1.0, "q_learning_ct": 1.0}
    value = factor.get(run.method, 1.0)
    if run.arena == "arena3":
        value = {"random": 0.9, "dynamic_window": 1.1}.get(run.method, value)
    if run.method in ("r_learning", "r_learning_algorithmic") and run.robots >= 28:
        value = 1.2
    if run.method == "r_learning" and run.reward == "omega":
        value *= 0.5
    if run.method == "r_learning_algorithmic":
        value *= 0.8
    return BASE[run.arena] * value


def make_rows(experiment, mean=paper_like, noise: float = 1.0) -> dict:
    rows = []
    for run in expand(experiment):
        row = run.settings()
        curve = [min(10, 2 * (i + 1)) for i in range(36)] if run.learns else []
        pucks = round(mean(run) + noise * ((run.seed % 3) - 1))
        row.update(
            pucks=pucks, pucks_learning=sum(curve),
            stages=10, mean_c_s=1.0, mean_p_s=5.0, learning_stages=100,
            learner_states={"modular": 16}.get(run.method, 256) if run.learns else 0,
            learner_bytes={"modular": 2088}.get(run.method, 16392) if run.learns else 0,
            curve=curve, wall_seconds=0.0, completed=9, total_c_s=9.0, total_p_s=45.0,
            c_fraction=9.0 / 54.0, mean_reward=0.5,
        )  # fmt: skip
        if run.learns:  # learning adds 5 pucks, 4 or 6 by seed; the oracle 10 over fresh
            fresh = pucks - 5 - (run.seed % 2) * 2 + 1
            row.update(fresh_pucks=fresh, fresh_stages=12, fresh_mean_reward=0.25)
            row.update(oracle_pucks=fresh + 10, oracle_stages=12, oracle_mean_reward=0.75)
        rows.append(row)
    return index_rows(rows)


@pytest.fixture(scope="module")
def experiment():
    return with_overrides(load_experiment(PAPER), {"sweep.seeds.count": 3})


def test_paper_like_data_agrees_with_every_claim(experiment) -> None:
    verdicts = [c.verdict for c in check_claims(experiment, make_rows(experiment))]
    assert verdicts == ["agrees"] * 7


def test_contradicting_data_is_reported(experiment) -> None:
    def contrary(run: RunSpec) -> float:
        value = paper_like(run)
        if run.method == "r_learning" and run.reward == "delta" and run.robots >= 28:
            value *= 0.7  # R-learning behind at high density: claim 2 fails
        if run.method == "r_learning_algorithmic":
            value *= 2.0  # algorithmic ahead: claim 7 fails
        if run.method == "modular" and run.reward == "omega":
            value *= 0.5  # modular falls with omega too: claim 6 only partly
        return value

    results = check_claims(experiment, make_rows(experiment, contrary))
    verdicts = {c.number: c.verdict for c in results}
    assert verdicts[2] == "disagrees" and verdicts[7] == "disagrees"
    assert verdicts[6] == "partly"
    assert verdicts[1] == verdicts[3] == verdicts[4] == "agrees"


def test_missing_runs_are_not_run(experiment) -> None:
    rows = {k: v for k, v in make_rows(experiment).items() if v["arena"] != "arena2"}
    verdicts = {c.number: c.verdict for c in check_claims(experiment, rows)}
    assert verdicts[4] == "not run"
    assert verdicts[1] == "agrees"


def test_report_and_figures(experiment, tmp_path: Path) -> None:
    rows = make_rows(experiment)
    written = plot_all(experiment, rows, tmp_path / "img")
    # 4 comparisons x 3 arenas, 3 learning-curve, 3 learned-vs-fresh and 3 reward
    # figures, memory.
    assert len(written) == 12 + 3 + 3 + 3 + 1
    assert all(path.stat().st_size > 10_000 for path in written)
    text = render_report(experiment, rows, tmp_path / "img", tmp_path / "r.md", "cmd")
    assert text.count("**agrees**") >= 7
    assert "Runs finished: 729 of 729" in text
    assert "| Modular (sigma in degrees) | Modular (sigma in steps) |" in text.replace(
        "arena | robots | ", ""
    )
    # Curves go 2, 4, 6, 8, 10, 10, ...: the 3-window mean stays >= 9 from
    # windows 4-6 (8, 10, 10) on, so converged after 6 windows of 20 min; the first
    # quarter (9 windows) averages 7.8.
    assert "| Modular (Δ reward) | arena1 | 2.0 h (8 → 10); fresh 95 |" in text
    # 8 x 2 x 8 values and counts (2,048 B), the bonus scale's min, max (16 B) and
    # running statistics (24 B)
    assert "| Modular | binary | 16 | 2,088 | 2,088 |" in text and "Krembot" in text
    assert "43,046,721" in text


def test_noisy_data_is_inconclusive(experiment) -> None:
    # Three seeds spread by +-40 % of the mean: no test can tell, either way.
    results = check_claims(experiment, make_rows(experiment, noise=40.0))
    verdicts = {c.number: c.verdict for c in results}
    assert verdicts[3] == "inconclusive" and verdicts[1] == "inconclusive"
    assert "0 agree, 0 disagree" in results[2].summary


def test_partly_when_some_points_agree(experiment) -> None:
    def half(run: RunSpec) -> float:
        value = paper_like(run)
        if run.method == "modular" and run.arena == "arena2":
            value *= 0.5  # modular far from dynamic window in arena 2 only
        return value

    results = {c.number: c for c in check_claims(experiment, make_rows(experiment, half))}
    assert results[3].verdict == "partly"
    assert "9 agree, 9 disagree, 0 inconclusive of 18" in results[3].summary


READINGS = {
    "readings": [
        {"name": "default"},
        {"name": "heading", "label": "heading vote", "robot": {"council.sigma": 3.0},
         "applies_to": ["modular"]},
    ]
}  # fmt: skip


def test_report_matrix_by_readings_fresh_and_stage_tables(experiment, tmp_path: Path) -> None:
    two = with_overrides(experiment, READINGS)
    rows = make_rows(two)
    assert len(rows) == 729 + 3 * 9 * 3 * 3  # modular's 3 lines again under "heading"
    written = plot_all(two, rows, tmp_path / "img", ["heading"])
    assert tmp_path / "img" / "paper_fresh_arena1_heading.png" in written
    text = render_report(two, rows, tmp_path / "img", tmp_path / "r.md", "cmd")
    assert "| # | claim | default | heading vote |" in text
    matrix = text[text.index("## The claims by the readings") :]
    assert matrix.count("| **agrees** (") >= 7  # every claim, both readings
    assert "## The seven claims: heading vote" in text
    # learned - fresh is 4 or 6 by seed: seeds 0, 1, 2 give 4, 6, 4
    modular = "| Modular (Δ reward, vectorial actions) | arena1 | 4 | 3 |"
    row = next(line for line in text.splitlines() if line.startswith(modular))
    # learned - fresh 4, 6, 4; oracle - fresh 10: a share of 4.7 / 10; Wilcoxon's smallest
    # one-sided p with 3 seeds is 1/8
    assert "| +4.7 [+1.8, +7.5] | 0.125 | +47 % [+40, +60] | too few seeds |" in row
    assert "paired t interval" in text and "Wilcoxon signed-rank" in text
    assert "| C / (C + P) | 0.167 |" in text
    assert "paper_fresh_arena2.png" in text and "paper_fresh_arena2_heading.png" in text
    assert text.count("### Collision stages per method") == 1  # the first reading only


def test_a_probe_gets_its_learned_minus_fresh_table(experiment, tmp_path: Path) -> None:
    rows = make_rows(experiment)
    probe = with_overrides(experiment, {"name": "long"})  # paper.yaml: 12 h of learning
    text = render_report(
        experiment, rows, tmp_path / "img", tmp_path / "r.md", "cmd", probes=[(probe, rows)]
    )
    section = text[
        text.index("### Structure, learning and the bound (12 h of learning, `long`)") :
    ]
    assert "| Modular (Δ reward, vectorial actions) | arena1 | 4 | 3 |" in section
    assert "| +4.7 [+1.8, +7.5] |" in section


def test_each_readings_effect_against_its_base(experiment, tmp_path: Path) -> None:
    two = with_overrides(experiment, READINGS)

    def louder(run: RunSpec) -> float:  # the heading reading delivers 50 % more
        return paper_like(run) * (1.5 if dict(run.robot).get("council.sigma") else 1.0)

    text = render_report(two, make_rows(two, louder), tmp_path / "img", tmp_path / "r.md", "c")
    section = text[text.index("## What each reading changes") :]
    row = next(line for line in section.splitlines() if line.startswith("| heading vote |"))
    assert "| +50 % (up 27, down 0 of 27) |" in row  # modular (delta), 3 arenas x 9 counts
    assert "(not this method)" in row  # random, dynamic window: not under this reading


def test_measured_causes_stand_beside_their_claims(experiment, tmp_path: Path) -> None:
    from swarm_harness.experiments.report import load_notes

    notes_file = tmp_path / "notes.yaml"
    notes_file.write_text("3: >-\n  the council's\n  bound\n")
    notes = load_notes(notes_file)
    assert notes == {3: "the council's bound"}
    text = render_report(
        experiment, make_rows(experiment), tmp_path / "i", tmp_path / "r.md", "c", notes=notes
    )
    claim3 = text[text.index("### Claim 3:") : text.index("### Claim 4:")]
    assert "Measured cause: the council's bound" in claim3
    assert "- Claim 3: the council's bound" in text
    notes_file.write_text("9: no such claim\n")
    with pytest.raises(ConfigError, match=r"claim numbers 1\.\.7"):
        load_notes(notes_file)


def test_links_only_to_figures_that_exist_when_asked(experiment, tmp_path: Path) -> None:
    rows = make_rows(experiment)
    (tmp_path / "img").mkdir()
    (tmp_path / "img" / "paper_methods_arena1.png").write_bytes(b"png")
    args = (experiment, rows, tmp_path / "img", tmp_path / "r.md", "c")
    text = render_report(*args, existing_figures_only=True)
    images = [line for line in text.splitlines() if line.startswith("![")]
    assert images == ["![methods arena1](img/paper_methods_arena1.png)"]
    assert len([x for x in render_report(*args).splitlines() if x.startswith("![")]) > 1


def test_results_made_before_the_fresh_control_say_so(experiment, tmp_path: Path) -> None:
    rows = make_rows(experiment)
    args = (experiment, rows, tmp_path / "img", tmp_path / "r.md", "c")
    assert "predate that protocol" not in render_report(*args)
    for row in rows.values():
        row.pop("fresh_pucks", None)
    assert "predate that protocol" in render_report(*args)


def test_the_memory_table_matches_measured_bytes_to_the_variant_that_ran() -> None:
    from swarm_harness.experiments.memory_table import _measured

    rows = {
        "a": {"method": "modular", "robot": "{}", "learner_bytes": 2088},
        "b": {"method": "modular", "robot": '{"ucb.arithmetic": "fixed"}', "learner_bytes": 804},
        "c": {"method": "modular", "robot": '{"method.state": "extended"}', "learner_bytes": 9256},
    }
    assert _measured(rows, "modular", "binary") == "2,088"
    assert _measured(rows, "modular", "binary/fixed") == "804"
    assert _measured(rows, "modular", "extended") == "9,256"
    assert _measured(rows, "modular", "extended/fixed") == "–"


def test_stores_without_the_oracle_say_so_and_name_their_versions(experiment, tmp_path) -> None:
    rows = make_rows(experiment)
    for index, row in enumerate(rows.values()):
        row.update(code_version="abc" if index % 2 else "def", wall_seconds=1.5)
    args = (experiment, rows, tmp_path / "img", tmp_path / "r.md", "c")
    text = render_report(*args)
    assert "predates the oracle arm" not in text
    assert "`paper` (12 h of learning): 729 rows, code versions `abc`, `def`, 1,094 s" in text
    for row in rows.values():
        row.pop("oracle_pucks", None)
    assert "predates the oracle arm" in render_report(*args)


def test_reward_against_deliveries_per_point(experiment, tmp_path: Path) -> None:
    rows = make_rows(experiment)
    for row in rows.values():  # reward ranks the runs as their pucks do
        row["mean_reward"] = row["pucks"] / 100.0
    text = render_report(experiment, rows, tmp_path / "img", tmp_path / "r.md", "c")
    section = text[text.index("### Reward against deliveries") :]
    row = next(line for line in section.splitlines() if line.startswith("| arena1 | 28 |"))
    # within modular: learned (reward = pucks / 100) and fresh (0.25) arms, 3 seeds
    assert row.split(" | ")[2].startswith("+1.00 (p ")  # across the six methods


def test_beyond_the_paper_section(experiment, tmp_path: Path) -> None:
    from swarm_harness.experiments.beyond import beyond_section

    rows = make_rows(experiment)
    text = "\n".join(beyond_section([(experiment, rows, "img")]))
    assert "**These readings are not the paper's**" in text
    line = next(
        x for x in text.splitlines() if x.startswith("| default | 12 h | Modular | arena1 | 28 |")
    )
    assert "| +47 % [+40, +60] | too few seeds | (reference) |" in line
