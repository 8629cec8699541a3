"""The paper's protocol for a batch of runs: learn, stop learning, evaluate.

A task's runs share an arena, a robot count and the phase lengths, so they
are one `sim_world.WorldBatch` of W worlds; the runs of each method (with its
reward and variant) are driven by one `swarm_rl.RobotBatch` over their
contiguous rows (world-major, N robots per world). Each world draws
only from its own seed's stream and each robot only from its own
(seed, robot id) stream, so a run gives the same result alone and in a batch
of any size, in any process.

Per run:

1. reset the world from the run's seed;
2. ``learning_hours`` of simulated time with learning on, counting pucks
   delivered per learning-curve window; non-learning methods run the same
   time as a warm-up (nothing learns, the world runs), so that every method
   starts its evaluation from comparable worlds;
3. learning off (greedy policy, no updates), stage counters reset: a
   snapshot of the worlds (`WorldBatch.clone`) and of the robots' runtime
   state (`persistence.runtime_copy`);
4. ``evaluation_minutes`` from one copy of the snapshot with the learned
   tables (no reset between the phases): the pucks delivered are the
   paper's metric; for learning methods also from a second, identical copy
   with fresh (untrained) tables and the same foraging, stage and random
   state: the *fresh* control, what the method's structure gives without
   learning; and from a third, with every learner that is asked voting what
   dynamic window would choose (`oracle`): the *oracle* bound, what a
   perfect learner could reach through the same structure. The fresh and
   learned arms differ only by their tables; the oracle only by its votes.

Both arms run from copies, never from the original world: two copies of one
snapshot are bit-identical, but a copy and the original are not (the copy's
contact tree is rebuilt, so Chipmunk solves contacts in another order).
Measured here, copying 10 worlds of 36 robots takes about 70 ms, some 55
ticks of that batch; the fresh and oracle arms add two evaluation phases
per learning run (the oracle's on the hybrid path, since the one-pass
kernel does not implement it).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from sim_world.backend import make_world_batch
from sim_world.world import WorldBatch
from swarm_contracts.configio import with_overrides
from swarm_contracts.provenance import settings_hash
from swarm_contracts.types import Command, Observation
from swarm_harness.experiments.oracle import make_oracle
from swarm_harness.experiments.sweep import RunSpec, Task, world_config
from swarm_rl.config import RobotConfig, load_robot_config
from swarm_rl.persistence import runtime_copy
from swarm_rl.robot import ArenaGeometry, RobotBatch

__all__ = ["learner_memory", "robot_config", "run_task", "world_config"]

PROGRESS_TICKS = 500
"""Ticks between progress reports."""


def robot_config(run: RunSpec) -> RobotConfig:
    """The robot configuration of `run`: robot.yaml with its method, reward and overrides."""
    settings: dict[str, object] = {"method.name": run.method}
    if run.learns:
        settings["reward.kind"] = run.reward
    settings.update(dict(run.robot))
    return with_overrides(load_robot_config(), settings, "experiment file: robot")


def learner_memory(robots: RobotBatch) -> tuple[int, int]:
    """(states the learner's tables index, bytes of learner state) per robot."""
    arrays = robots.learner_arrays()
    if not arrays:
        return 0, 0
    size = sum(int(array[0].nbytes) for array in arrays.values())
    return type(robots.method).layouts()[robots.config.method.state].states, size


class Swarms:
    """The robots of a task: one `RobotBatch` per robot configuration, rows in order.

    The WorldBatch's rows are world-major and the task's runs are sorted by
    configuration, so each configuration's robots are one contiguous slice.
    """

    def __init__(self, parts: list[tuple[slice, RobotBatch, bool]], robots: int) -> None:
        self.parts = parts
        """(rows, batch, learns) per robot configuration, in row order."""
        self.robots = robots

    @classmethod
    def build(cls, runs: tuple[RunSpec, ...], geometry: ArenaGeometry, dt: float) -> Swarms:
        """The robots of `runs` (one world each, in order) in an arena of `geometry`, on the
        world's tick `dt` (s)."""
        parts = []
        n, start = runs[0].robots, 0
        while start < len(runs):
            stop = start
            while stop < len(runs) and runs[stop].robot_key == runs[start].robot_key:
                stop += 1
            seeds = [run.seed for run in runs[start:stop]]
            learns = runs[start].learns
            config = robot_config(runs[start])
            batch = RobotBatch.for_worlds(config, geometry, seeds, n, dt=dt, learning=learns)
            parts.append((slice(start * n, stop * n), batch, learns))
            start = stop
        return cls(parts, n)

    def control(self, tables: bool = False) -> Swarms:
        """The learning parts only, rows re-based, as `persistence.runtime_copy` copies:
        the same runtime state with fresh tables (or, with `tables`, the same tables)."""
        parts, start = [], 0
        for rows, batch, learns in self.parts:
            if learns:
                size = rows.stop - rows.start
                copy = runtime_copy(batch, tables=tables)
                parts.append((slice(start, start + size), copy, True))
                start += size
        return Swarms(parts, self.robots)

    def oracle(self) -> Swarms:
        """The learning parts only, rows re-based, each method replaced by its oracle
        (`swarm_harness.experiments.oracle`), in the same runtime state."""
        swarms = self.control(tables=True)
        for _, batch, _ in swarms.parts:
            make_oracle(batch)
        return swarms

    def act(self, observation: Observation) -> Command:
        """One tick of every robot; the commands in row order."""
        if len(self.parts) == 1:
            return self.parts[0][1].act(observation)
        return Command.concatenate(
            [batch.act(observation.select(rows)) for rows, batch, _ in self.parts]
        )

    def stop_learning(self) -> None:
        """Learning off (greedy, no updates) and stage counters restarted."""
        for _, batch, _ in self.parts:
            batch.learning = False
            batch.reset_counters()

    def counters(self, field: str) -> np.ndarray:
        """A `StageCounters` field (B,) of every robot, in row order."""
        return np.concatenate([getattr(batch.counters(), field) for _, batch, _ in self.parts])

    def memory(self) -> list[tuple[int, int]]:
        """(states, bytes) per robot of each row's learner, one entry per world."""
        out = []
        for rows, batch, _ in self.parts:
            out += [learner_memory(batch)] * ((rows.stop - rows.start) // self.robots)
        return out


def _phase(
    world: WorldBatch,
    robots: Swarms,
    observation: Observation,
    ticks: int,
    window: int,
    progress: Callable[[int], None] | None,
) -> tuple[Observation, np.ndarray, np.ndarray]:
    """Run `ticks` ticks; returns (last observation, pucks (W,), pucks per window (W, k))."""
    worlds, per_world = world.worlds, world.robots
    delivered = np.zeros(worlds, dtype=np.int64)
    curve = np.zeros((worlds, ticks // window), dtype=np.int64)
    for tick in range(ticks):
        observation, events = world.step(robots.act(observation))
        if events.records:
            count = events.delivered.reshape(worlds, per_world).sum(axis=1)
            delivered += count
            if tick // window < curve.shape[1]:
                curve[:, tick // window] += count
        if progress is not None and (tick + 1) % PROGRESS_TICKS == 0:
            progress(PROGRESS_TICKS * world.rows)
    if progress is not None and ticks % PROGRESS_TICKS:
        progress((ticks % PROGRESS_TICKS) * world.rows)
    return observation, delivered, curve


def _ratio(numerator: float, denominator: float) -> float:
    return float(numerator / denominator) if denominator else math.nan


def _evaluate(world: WorldBatch, robots: Swarms, ticks: int, progress) -> list[dict]:
    """The evaluation phase in `world` (learning off); per world its result columns."""
    _, pucks, _ = _phase(world, robots, world.observe(), ticks, 1, progress)
    w = world.worlds
    totals = {
        name: _per_world(robots.counters(name), w)
        for name in ("stages", "completed", "collision_time", "productive_time", "reward")
    }
    out = []
    for k in range(w):
        c, p, done = (totals[n][k] for n in ("collision_time", "productive_time", "completed"))
        out.append(
            dict(
                pucks=int(pucks[k]),
                stages=int(totals["stages"][k]),
                completed=int(done),
                total_c_s=float(c),
                total_p_s=float(p),
                c_fraction=_ratio(c, c + p),
                mean_reward=_ratio(totals["reward"][k], done),
                mean_c_s=_ratio(c, done),
                mean_p_s=_ratio(p, done),
            )
        )
    return out


def _per_world(values: np.ndarray, worlds: int) -> np.ndarray:
    return values.reshape(worlds, -1).sum(axis=1)


FRESH_FIELDS = ("pucks", "stages", "completed", "total_c_s", "total_p_s", "c_fraction")
"""An extra arm's columns, each stored as ``<arm>_<name>`` (and <arm>_mean_reward)."""
EXTRA_ARMS = ("fresh", "oracle")
"""The evaluation arms of a learning run besides the learned one, by column prefix."""


def run_task(
    task: Task,
    progress: Callable[[int], None] | None = None,
    *,
    control_tables: str = "fresh",
    oracle: bool = True,
) -> list[dict]:
    """Run every run of `task` through the protocol; one result row per run.

    Learning (for non-learners: the same time as a warm-up), then learning
    off and a snapshot of the worlds and robots; the evaluation runs from one
    copy of the snapshot with the learned tables and, for learning methods,
    from another with fresh tables (`control_tables="learned"` gives the
    control arm the learned tables instead: a check that the arms differ
    only by their tables) and, unless not `oracle`, from a third with the
    oracle's votes. `progress` is called now and then with the robot-steps
    simulated since the last call.
    """
    runs = task.runs
    first = runs[0]
    if any(run.batch_key != first.batch_key for run in runs):
        raise ValueError("a task's runs must share arena, robot count, world and phases")
    started = time.perf_counter()
    wcfg = world_config(first)
    world = make_world_batch(wcfg, first.robots, len(runs))
    observation, _ = world.reset(seeds=[run.seed for run in runs])
    robots = Swarms.build(runs, ArenaGeometry.from_arena(wcfg.arena), wcfg.dt)
    w = len(runs)
    _, learned, curve = _phase(
        world, robots, observation, first.learning_ticks, first.window_ticks, progress
    )
    learning_stages = _per_world(robots.counters("stages"), w)
    robots.stop_learning()
    learners = [k for k, run in enumerate(runs) if run.learns]
    # Both arms start from copies of the snapshot, never from the original:
    # two copies are bit-identical, a copy and the original are not.
    control = robots.control(tables=control_tables == "learned")
    bound = robots.oracle() if learners and oracle else None
    fresh_world = world.clone(learners) if learners else None
    oracle_world = world.clone(learners) if bound is not None else None
    ticks = first.evaluation_ticks
    evaluation = _evaluate(world.clone(), robots, ticks, progress)
    fresh = _evaluate(fresh_world, control, ticks, progress) if learners else []
    bounds = _evaluate(oracle_world, bound, ticks, progress) if bound is not None else []
    arms = {
        "fresh": dict(zip(learners, fresh, strict=True)),
        "oracle": dict(zip(learners, bounds, strict=False)),
    }
    learning = {
        "pucks_learning": learned,
        "learning_stages": learning_stages,
        "curve": curve,
        "wall": (time.perf_counter() - started) / w,
    }
    return _rows(runs, wcfg, robots, evaluation, arms, learning)


def _rows(runs, wcfg, robots: Swarms, evaluation, arms: dict, learning: dict) -> list[dict]:
    """The task's result rows: settings, the arms, the learning phase, provenance."""
    memory = robots.memory()
    configs = {run.robot_key: robot_config(run) for run in runs}
    rows = []
    for k, run in enumerate(runs):
        row = run.settings()
        row["config_hash"] = settings_hash(wcfg, configs[run.robot_key])
        row.update(evaluation[k])
        for prefix in EXTRA_ARMS:
            arm = arms[prefix].get(k, {})
            fields = (*FRESH_FIELDS, "mean_reward")
            row.update({f"{prefix}_{name}": arm.get(name) for name in fields})
        row.update(
            pucks_learning=int(learning["pucks_learning"][k]),
            learning_stages=int(learning["learning_stages"][k]),
            learner_states=memory[k][0],
            learner_bytes=memory[k][1],
            curve=[int(v) for v in learning["curve"][k]],
            wall_seconds=learning["wall"],
        )
        rows.append(row)
    return rows
