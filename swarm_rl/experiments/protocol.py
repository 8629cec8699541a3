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
2. learning methods: ``learning_hours`` of simulated time with learning on,
   counting pucks delivered per learning-curve window;
3. learning off (greedy policy, no updates), stage counters reset, and
   ``evaluation_minutes`` in the same world (no reset between the phases):
   the pucks delivered now are the paper's metric.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from sim_world.config import WorldConfig, load_world_config
from sim_world.configio import ConfigError, with_overrides
from sim_world.types import Command, Observation
from sim_world.world import WorldBatch
from swarm_rl.config import RobotConfig, load_robot_config
from swarm_rl.experiments.sweep import RunSpec, Task
from swarm_rl.robot import ArenaGeometry, RobotBatch
from swarm_rl.states import FULL_STATES, SENSORS, STATES_PER_SENSOR

__all__ = ["learner_memory", "robot_config", "run_task", "world_config"]

PROGRESS_TICKS = 500
"""Ticks between progress reports."""


def world_config(run: RunSpec) -> WorldConfig:
    """The world configuration of `run`: the packaged world.yaml, its arena, its overrides."""
    config = load_world_config(arena=run.arena)
    if run.world:
        config = with_overrides(config, dict(run.world), "experiment file: world")
    if not math.isclose(config.dt, run.dt):
        raise ConfigError(f"experiment: world dt is {config.dt} s but the run assumes {run.dt} s")
    return config


def robot_config(run: RunSpec) -> RobotConfig:
    """The robot configuration of `run`: robot.yaml with its method, reward and overrides."""
    settings: dict[str, object] = {"method.name": run.method}
    if run.learns:
        settings["reward.kind"] = run.reward
    settings.update(dict(run.robot))
    settings["foraging.control_period"] = run.dt
    return with_overrides(load_robot_config(), settings, "experiment file: robot")


def learner_memory(robots: RobotBatch) -> tuple[int, int]:
    """(states the learner's tables index, bytes of learner state) per robot."""
    arrays = robots.learner_arrays()
    if not arrays:
        return 0, 0
    size = sum(int(array[0].nbytes) for array in arrays.values())
    method = robots.config.method
    per_sensor = SENSORS * STATES_PER_SENSOR.get(method.state, 0)
    return (per_sensor if method.name == "modular" else FULL_STATES), size


class Swarms:
    """The robots of a task: one `RobotBatch` per robot configuration, rows in order.

    The WorldBatch's rows are world-major and the task's runs are sorted by
    configuration, so each configuration's robots are one contiguous slice.
    """

    def __init__(self, runs: tuple[RunSpec, ...], geometry: ArenaGeometry) -> None:
        self.parts: list[tuple[slice, RobotBatch]] = []
        self.robots = n = runs[0].robots
        start = 0
        while start < len(runs):
            stop = start
            while stop < len(runs) and runs[stop].robot_key == runs[start].robot_key:
                stop += 1
            seeds = [run.seed for run in runs[start:stop]]
            batch = RobotBatch.for_worlds(
                robot_config(runs[start]), geometry, seeds, n, learning=runs[start].learns
            )
            self.parts.append((slice(start * n, stop * n), batch))
            start = stop

    def act(self, observation: Observation) -> Command:
        """One tick of every robot; the commands in row order."""
        if len(self.parts) == 1:
            return self.parts[0][1].act(observation)
        return Command.concatenate(
            [batch.act(observation.select(rows)) for rows, batch in self.parts]
        )

    def stop_learning(self) -> None:
        """Learning off (greedy, no updates) and stage counters restarted."""
        for _, batch in self.parts:
            batch.learning = False
            batch.reset_counters()

    def counters(self, field: str) -> np.ndarray:
        """A `StageCounters` field (B,) of every robot, in row order."""
        return np.concatenate([getattr(batch.counters(), field) for _, batch in self.parts])

    def memory(self) -> list[tuple[int, int]]:
        """(states, bytes) per robot of each row's learner, one entry per world."""
        out = []
        for rows, batch in self.parts:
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


def _per_world(values: np.ndarray, worlds: int) -> np.ndarray:
    return values.reshape(worlds, -1).sum(axis=1)


def run_task(task: Task, progress: Callable[[int], None] | None = None) -> list[dict]:
    """Run every run of `task` through the protocol; one result row per run.

    `progress` is called now and then with the robot-steps simulated since
    the last call.
    """
    runs = task.runs
    first = runs[0]
    if any(run.batch_key != first.batch_key for run in runs):
        raise ValueError("a task's runs must share arena, robot count, world and phases")
    started = time.perf_counter()
    wcfg = world_config(first)
    world = WorldBatch(wcfg, first.robots, len(runs))
    observation, _ = world.reset(seeds=[run.seed for run in runs])
    robots = Swarms(runs, ArenaGeometry.from_arena(wcfg.arena))
    w = len(runs)
    observation, learned, curve = _phase(
        world, robots, observation, first.learning_ticks, first.window_ticks, progress
    )
    learning_stages = _per_world(robots.counters("stages"), w)
    robots.stop_learning()
    _, pucks, _ = _phase(world, robots, observation, first.evaluation_ticks, 1, progress)
    completed = _per_world(robots.counters("completed"), w)
    total_c = _per_world(robots.counters("collision_time"), w)
    total_p = _per_world(robots.counters("productive_time"), w)
    stages = _per_world(robots.counters("stages"), w)
    memory = robots.memory()
    wall = (time.perf_counter() - started) / w
    rows = []
    for k, run in enumerate(runs):
        row = run.settings()
        row.update(
            pucks=int(pucks[k]),
            pucks_learning=int(learned[k]),
            stages=int(stages[k]),
            mean_c_s=float(total_c[k] / completed[k]) if completed[k] else math.nan,
            mean_p_s=float(total_p[k] / completed[k]) if completed[k] else math.nan,
            learning_stages=int(learning_stages[k]),
            learner_states=memory[k][0],
            learner_bytes=memory[k][1],
            curve=[int(v) for v in curve[k]],
            wall_seconds=wall,
        )
        rows.append(row)
    return rows
