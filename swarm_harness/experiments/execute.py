"""Running a sweep's work items: in this process, on a local process pool, or on Dask.

Every path runs the same function, `protocol.run_task`, on the same tasks, and
every run's result depends only on its own settings and seed, so the three
paths give identical results. The main process is the only writer of the
results store: it appends each task's rows as soon as the task finishes.
"""

from __future__ import annotations

import multiprocessing
import os
import queue
import signal
import threading
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing.managers import SyncManager

from swarm_contracts.ros import lifeline
from swarm_harness.experiments.sweep import Task

__all__ = ["Progress", "run_dask", "run_local"]

Progress = Callable[[int], None]
"""Called with a number of robot-steps just simulated."""
Work = Callable[[Task, Progress | None], list[dict]]
"""Runs one task; reports progress in robot-steps; returns its result rows."""


def run_local(
    work: Work, tasks: Sequence[Task], workers: int, progress: Progress | None = None
) -> Iterator[tuple[Task, list[dict]]]:
    """Yield (task, rows) as tasks finish, on `workers` processes (1: in this process)."""
    if workers <= 1:
        for task in tasks:
            yield task, work(task, progress)
        return
    # Workers send robot-step counts through a queue; a thread in this process
    # forwards them to the progress bar, so long tasks still move the bar.
    # Every process started here stops when this one dies, even by SIGKILL
    # (a parent-death signal): a killed sweep leaves no workers computing on.
    context = multiprocessing.get_context("spawn")
    manager = SyncManager(ctx=context)
    manager.start(_die_with_parent, (os.getpid(),))
    steps = manager.Queue() if progress is not None else None
    stop = threading.Event()
    forwarder = threading.Thread(target=_forward, args=(steps, progress, stop), daemon=True)
    if steps is not None:
        forwarder.start()
    pool = ProcessPoolExecutor(
        max_workers=workers, mp_context=context, initializer=_die_with_parent,
        initargs=(os.getpid(),),
    )  # fmt: skip
    try:
        futures = {pool.submit(_call, work, task, steps): task for task in tasks}
        for future in as_completed(futures):
            yield futures[future], future.result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        stop.set()
        if steps is not None:
            forwarder.join()
        manager.shutdown()


def _die_with_parent(parent: int) -> None:
    """In a worker: SIGTERM when process `parent` (the sweep) dies."""
    os.environ[lifeline.PARENT] = str(parent)
    lifeline.follow_parent(signal.SIGTERM)


def _call(work: Work, task: Task, steps: queue.Queue | None) -> list[dict]:
    report = steps.put if steps is not None else None
    return work(task, report)


def _forward(steps: queue.Queue | None, progress: Progress | None, stop: threading.Event) -> None:
    while steps is not None and progress is not None:
        try:
            progress(steps.get(timeout=0.2))
        except queue.Empty:
            if stop.is_set():
                return
        except (EOFError, OSError):  # the manager went away at shutdown
            return


def run_dask(
    work: Work, tasks: Sequence[Task], scheduler: str, progress: Progress | None = None
) -> Iterator[tuple[Task, list[dict]]]:
    """Yield (task, rows) as tasks finish on the Dask cluster at address `scheduler`.

    The workers must have this project installed (the same version). Progress
    advances when a task finishes.
    """
    from distributed import Client
    from distributed import as_completed as dask_completed

    with Client(scheduler) as client:
        futures = {}
        for task in tasks:
            future = client.submit(work, task, None, key=f"swarm-task-{task.task_id}", pure=False)
            futures[future] = task
        for future in dask_completed(list(futures)):
            task = futures[future]
            rows = future.result()
            if progress is not None:
                progress(task.robot_steps)
            yield task, rows
