"""A tiny sweep end to end on the real cores: results, resumption, batching, Dask.

The sweep is small (1 arena, 4 and 8 robots, 2 seeds, 72 simulated seconds of
learning, 30 of evaluation) so the whole module takes seconds; it checks the
machinery, not the paper's numbers.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from swarm_contracts.provenance import code_version
from swarm_harness.experiments.cli import main
from swarm_harness.experiments.protocol import run_task
from swarm_harness.experiments.runner import run_sweep
from swarm_harness.experiments.schema import load_experiment
from swarm_harness.experiments.store import RESULT_COLUMNS, ResultStore
from swarm_harness.experiments.sweep import Task, expand, make_tasks

TINY = """
name: tiny
sweep: {arenas: [arena1], robots: [4, 8], seeds: {first: 0, count: 2}}
protocol: {learning_hours: 0.02, evaluation_minutes: 0.5, curve_window_minutes: 0.2}
execution: {rows_per_batch: 16}
comparisons:
  - {name: methods, title: Modular vs random, methods: [modular, random]}
  - {name: rewards, methods: [modular], rewards: [delta, omega]}
"""


def deterministic(row: dict) -> dict:
    """A row's deterministic columns (not the wall time), NaN made comparable."""
    return {k: "nan" if row[k] != row[k] else row[k] for k in RESULT_COLUMNS}


def results(directory: Path) -> list[dict]:
    """The deterministic columns of every row of the store at `directory`."""
    return [deterministic(row) for row in ResultStore(directory).rows()]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("tiny") / "tiny.yaml"
    path.write_text(TINY)
    return path


@pytest.fixture(scope="module")
def reference(tiny: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The tiny sweep run once, uninterrupted, on a local pool of two processes."""
    out = tmp_path_factory.mktemp("reference")
    summary = run_sweep(load_experiment(tiny), out, workers=2, show_progress=False)
    assert summary.ran == summary.runs == 12 and summary.skipped == 0
    return out


def test_end_to_end_results_figures_report(
    tiny: Path, reference: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rows = results(reference)
    assert len(rows) == 12 and (reference / "results.parquet").is_file()
    assert not list((reference / "parts").glob("*.parquet"))  # compacted
    assert {row["method"] for row in rows} == {"modular", "random"}
    for row in rows:
        assert row["pucks"] >= 0 and row["stages"] >= 0
        if row["method"] == "modular":
            assert len(row["curve"]) == 6  # 72 s of learning in 12-s windows
            assert sum(row["curve"]) <= row["pucks_learning"]
            assert row["learner_states"] == 16 and row["learner_bytes"] > 0
        else:
            # the warm-up: as long as the learning phase, nothing learns
            assert len(row["curve"]) == 6 and row["fresh_pucks"] is None
            assert row["learner_bytes"] == 0
    assert sum(row["pucks"] for row in rows) > 0  # robots do deliver pucks
    # Rerunning skips every finished run.
    assert main(["run", str(tiny), "--out", str(reference), "--no-progress"]) == 0
    assert "12 already done (skipped), 0 run now" in capsys.readouterr().out
    figures, report = tmp_path / "img", tmp_path / "reproduction.md"
    assert main(["plots", str(reference), "--figures", str(figures)]) == 0
    names = sorted(p.name for p in figures.glob("*.png"))
    assert names == [
        "tiny_curves_arena1.png",
        "tiny_fresh_arena1.png",
        "tiny_memory.png",
        "tiny_methods_arena1.png",
        "tiny_reward_vs_pucks_arena1.png",
        "tiny_rewards_arena1.png",
    ]
    args = ["report", str(reference), "--figures", str(figures), "--output", str(report)]
    assert main(args) == 0
    text = report.read_text()
    assert "Runs finished: 12 of 12" in text
    assert "### Claim 7" in text and "img/tiny_methods_arena1.png" in text
    # Claims needing arenas or methods this sweep did not run say so.
    assert "**not run**" in text
    assert "## The claims by the readings" in text and "### Structure, learning and" in text
    fresh = text[text.index("### Structure, learning and") : text.index("### Reward against")]
    assert "| Modular (Δ reward, vectorial actions) | arena1 | " in fresh
    assert "Random" not in fresh  # no fresh arm for the fixed methods
    assert "predates the oracle arm" not in fresh  # this store has the oracle arm
    # Per reading: a reading the experiment does not have is a one-line error.
    assert main(["plots", str(reference), "--figures", str(figures), "--reading", "nope"]) == 2
    assert main([*args, "--reading", "default"]) == 0
    stored = ResultStore(reference).rows()
    assert {row["code_version"] for row in stored} == {code_version()}
    assert all(len(row["config_hash"]) == 16 for row in stored)
    assert all(row["fresh_pucks"] >= 0 for row in stored if row["method"] == "modular")


def test_killed_sweep_resumes(tiny: Path, reference: Path, tmp_path: Path, source_env) -> None:
    out = tmp_path / "killed"
    command = [sys.executable, "-m", "swarm_harness.experiments", "run", str(tiny)]
    command += ["--out", str(out), "--workers", "1", "--no-progress"]
    process = subprocess.Popen(command, env=source_env, start_new_session=True)
    try:
        deadline = time.monotonic() + 60.0
        while not list((out / "parts").glob("*.parquet")) and process.poll() is None:
            assert time.monotonic() < deadline, "no work item finished within 60 s"
            time.sleep(0.05)
        assert process.poll() is None, "the sweep finished before it could be killed"
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    finished = ResultStore(out).finished()
    assert 0 < len(finished) < 12
    summary = run_sweep(load_experiment(tiny), out, workers=1, show_progress=False)
    assert summary.skipped == len(finished) and summary.ran == 12 - len(finished)
    assert results(out) == results(reference)


def test_a_killed_sweep_leaves_no_worker_processes(tiny: Path, tmp_path: Path, source_env) -> None:
    # SIGKILL to the sweep alone (not its process group, as a scheduler or an
    # OOM killer would): its pool workers and queue manager must stop too.
    from proctree import alive, descendants

    command = [sys.executable, "-m", "swarm_harness.experiments", "run", str(tiny)]
    command += ["--out", str(tmp_path / "out"), "--workers", "2", "--no-progress"]
    process = subprocess.Popen(command, env=source_env)
    try:
        deadline = time.monotonic() + 60.0
        while len(children := descendants(process.pid)) < 3:  # manager + 2 workers
            assert process.poll() is None, "the sweep ended before it could be killed"
            assert time.monotonic() < deadline, f"no pool within 60 s: {children}"
            time.sleep(0.05)
    finally:
        process.kill()
        process.wait()
    deadline = time.monotonic() + 20.0
    while alive(children):  # they get SIGTERM from the kernel at once
        assert time.monotonic() < deadline, f"workers left running: {alive(children)}"
        time.sleep(0.1)


def test_batched_and_alone_give_the_same_run(tiny: Path) -> None:
    runs = [run for run in expand(load_experiment(tiny)) if run.robots == 8]
    learners = [run for run in runs if run.learns]  # modular with delta and omega, 2 seeds
    (task,) = make_tasks(learners, rows_per_batch=100)
    assert len(task.runs) == 4 and len({run.robot_key for run in task.runs}) == 2
    batched = {row["run_id"]: row for row in run_task(task)}
    one = next(run for run in learners if run.reward == "omega" and run.seed == 1)
    alone = run_task(Task((one,)))[0]
    twin = batched[one.run_id]
    assert alone["pucks"] == twin["pucks"]
    assert deterministic(alone) == deterministic(twin)


def test_dask_gives_the_local_results(tiny: Path, reference: Path, tmp_path: Path) -> None:
    import distributed  # a pinned dependency: its absence is a failure, not a skip

    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as cluster:
        summary = run_sweep(
            load_experiment(tiny), tmp_path, scheduler=cluster.scheduler_address,
            show_progress=False,
        )  # fmt: skip
    assert summary.ran == 12
    assert results(tmp_path) == results(reference)
