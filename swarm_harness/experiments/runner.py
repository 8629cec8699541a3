"""A sweep from an experiment file to a results directory, resumable at any point."""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from swarm_contracts.configio import ConfigError
from swarm_contracts.provenance import check_versions, code_version
from swarm_harness.experiments.execute import run_dask, run_local
from swarm_harness.experiments.schema import Experiment
from swarm_harness.experiments.store import ResultStore
from swarm_harness.experiments.sweep import RunSpec, expand, make_tasks

__all__ = ["SweepSummary", "check_configs", "run_sweep"]


@dataclass(frozen=True)
class SweepSummary:
    """What one call of `run_sweep` did."""

    runs: int
    """Runs in the experiment."""
    skipped: int
    """Runs already in the results store, not run again."""
    ran: int
    """Runs simulated by this call."""
    robot_steps: int
    """Robot-steps simulated by this call."""
    wall_seconds: float
    """Wall time of this call."""


def check_configs(runs: list[RunSpec]) -> int:
    """Build every run's world and robot configuration before anything is simulated:
    a bad override key fails here (a `ConfigError` naming it). Returns how many
    distinct configurations there are."""
    from swarm_harness.experiments.protocol import robot_config, world_config  # needs the cores

    worlds = {(run.arena, run.world): run for run in runs}
    robots = {run.robot_key: run for run in runs}
    for build, chosen in ((world_config, worlds), (robot_config, robots)):
        for run in chosen.values():
            try:
                build(run)
            except ConfigError as error:
                raise ConfigError(f"reading {run.reading!r} ({run.method}): {error}") from None
    return len(worlds) * len(robots)


def run_sweep(
    experiment: Experiment,
    out: str | os.PathLike[str],
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    show_progress: bool = True,
    readings: list[str] | None = None,
    allow_mixed_versions: bool = False,
) -> SweepSummary:
    """Run every run of `experiment` (of `readings`, default all) not yet in the store at `out`.

    Runs go to a process pool of `workers` processes (default: one per core),
    or to the Dask scheduler at address `scheduler`. Each finished task is
    appended to the store at once, every row stamped with the code version;
    at the end the store is compacted. A store with
    rows of another code version is refused unless `allow_mixed_versions`.
    """
    store = ResultStore(out)
    runs = expand(experiment, readings)
    check_configs(runs)
    version = code_version()
    if not allow_mixed_versions:
        check_versions(store.versions(), version, str(store.root))
    store.root.mkdir(parents=True, exist_ok=True)
    _write_experiment(experiment, store.root)
    done = store.finished()
    pending = [run for run in runs if run.run_id not in done]
    tasks = make_tasks(pending, experiment.execution.rows_per_batch)
    total = sum(task.robot_steps for task in tasks)
    started = time.perf_counter()
    bar = tqdm(
        total=total,
        unit="robot-step",
        unit_scale=True,
        disable=not show_progress,
        desc=f"{experiment.name}: {len(pending)} runs ({len(runs) - len(pending)} done before)",
        smoothing=0.05,
    )
    with bar:
        _execute(tasks, store, version, bar.update, workers, scheduler)
    store.compact()
    return SweepSummary(
        runs=len(runs),
        skipped=len(runs) - len(pending),
        ran=len(pending),
        robot_steps=total,
        wall_seconds=time.perf_counter() - started,
    )


def _execute(tasks, store: ResultStore, version: str, progress, workers, scheduler) -> None:
    """Run `tasks` locally or on Dask; append each task's rows, stamped, as it finishes."""
    from swarm_harness.experiments.protocol import run_task  # needs the cores

    if scheduler:
        finished = run_dask(run_task, tasks, scheduler, progress)
    else:
        count = workers if workers is not None else (os.cpu_count() or 1)
        finished = run_local(run_task, tasks, count, progress)
    for task, rows in finished:
        for row in rows:
            row["code_version"] = version
        store.append(rows, task.task_id)


def _write_experiment(experiment: Experiment, root: Path) -> None:
    # The experiment as run, next to its results, so plots and the report can be
    # regenerated from the directory alone.
    path = root / "experiment.json"
    text = json.dumps(experiment.model_dump(mode="json"), indent=2, sort_keys=True) + "\n"
    if not path.exists() or path.read_text() != text:
        temporary = root / ".experiment.json.tmp"
        temporary.write_text(text)
        os.replace(temporary, path)
