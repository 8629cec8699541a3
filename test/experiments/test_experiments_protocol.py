"""The protocol: warm-up for non-learners, the fresh control arm, world snapshots.

Small on purpose (arena 1, 4 robots, tens of simulated seconds): these check
the protocol's properties, not the paper's numbers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from sim_world.config import load_world_config
from sim_world.world import WorldBatch
from swarm_contracts.configio import from_mapping
from swarm_contracts.types import Command
from swarm_harness.experiments.oracle import make_oracle
from swarm_harness.experiments.protocol import robot_config, run_task
from swarm_harness.experiments.schema import Experiment
from swarm_harness.experiments.store import FRESH_COLUMNS, ORACLE_COLUMNS, long_rows
from swarm_harness.experiments.sweep import Task, expand
from swarm_rl.actions import dynamic_window
from swarm_rl.persistence import runtime_copy
from swarm_rl.robot import ArenaGeometry, RobotBatch

SMALL = """
name: small
sweep: {arenas: [arena1], robots: [4], seeds: {first: 3, count: 2}}
protocol: {learning_hours: 0.01, evaluation_minutes: 0.5, curve_window_minutes: 0.1}
comparisons:
  - {name: methods, methods: [modular, random, r_learning]}
"""


def experiment_from(text: str) -> Experiment:
    """An experiment from YAML text."""
    return from_mapping(Experiment, yaml.safe_load(text), "test")


def same(a: object, b: object) -> bool:
    """Equal, NaN equal to NaN."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


@pytest.fixture(scope="module")
def small() -> Experiment:
    return experiment_from(SMALL)


@pytest.fixture(scope="module")
def batched(small: Experiment) -> list[dict]:
    """Every run of the small experiment in one task (one WorldBatch)."""
    runs = tuple(sorted(expand(small), key=lambda r: (r.method, r.seed)))
    return run_task(Task(runs))


def test_non_learners_warm_up_as_long_as_learners(small: Experiment, batched) -> None:
    runs = expand(small)
    assert {run.learning_hours for run in runs} == {0.01}
    assert {run.learning_ticks for run in runs} == {360}
    for row in batched:
        assert len(row["curve"]) == 6 and row["learning_stages"] > 0
        if row["method"] == "random":
            assert all(row[c] is None for c in (*FRESH_COLUMNS, *ORACLE_COLUMNS))
        else:
            assert row["fresh_pucks"] >= 0 and row["fresh_completed"] >= 0
            assert row["oracle_pucks"] >= 0 and row["oracle_completed"] >= 0


def test_long_rows_give_one_row_per_arm(batched) -> None:
    arms = {}
    for row in long_rows(batched):
        arms.setdefault(row["method"], set()).add(row["arm"])
        assert "fresh_pucks" not in row and "oracle_pucks" not in row
    assert arms == {"random": {"learned"}, "modular": {"learned", "fresh", "oracle"},
                    "r_learning": {"learned", "fresh", "oracle"}}  # fmt: skip


@pytest.mark.parametrize("method", ["modular", "r_learning"])
def test_the_oracle_votes_dynamic_windows_choice(small: Experiment, method: str) -> None:
    config = load_world_config(arena="arena1")
    world = WorldBatch(config, 6, 2)
    observation, _ = world.reset(seeds=[0, 1])
    run = next(r for r in expand(small) if r.method == method)
    robots = RobotBatch.for_worlds(
        robot_config(run),
        ArenaGeometry.from_arena(config.arena),
        [0, 1],
        6,
        learning=False,
        dt=config.dt,
    )
    make_oracle(robots)
    clearance = robots.config.avoidance.dynamic_window_clearance
    voted = 0
    for _ in range(600):
        command = robots.act(observation)
        choice = robots.decisions
        if choice is not None:
            best = dynamic_window(np.asarray(observation.ranges)[choice.rows], clearance)
            if method == "modular":
                blocked = choice.sensor_state > 0
                assert np.array_equal(
                    choice.votes[blocked], np.broadcast_to(best[:, None], blocked.shape)[blocked]
                )
                voted += int(blocked.sum())
            else:
                assert np.array_equal(choice.action, best)
                voted += len(choice.rows)
        observation, _ = world.step(command)
    assert robots.core == "hybrid" and voted > 0


def test_result_columns(batched) -> None:
    for row in batched:
        c, p = row["total_c_s"], row["total_p_s"]
        assert row["completed"] <= row["stages"]
        assert same(row["c_fraction"], c / (c + p) if c + p else math.nan)
        if row["completed"]:
            assert math.isclose(row["mean_c_s"], c / row["completed"])


def test_fresh_arm_with_learned_tables_is_the_learned_arm(small: Experiment, batched) -> None:
    runs = tuple(sorted(expand(small), key=lambda r: (r.method, r.seed)))
    check = run_task(Task(runs), control_tables="learned")
    for row, reference in zip(check, batched, strict=True):
        if row["method"] == "random":
            continue
        for name in ("pucks", "stages", "completed", "total_c_s", "total_p_s", "mean_reward"):
            assert same(row[f"fresh_{name}"], row[name]), (row["method"], name)
            assert same(row[name], reference[name])  # the learned arm is unchanged


def test_each_run_alone_equals_batched(small: Experiment, batched) -> None:
    by_id = {row["run_id"]: row for row in batched}
    for run in expand(small):
        if run.seed != 4:
            continue
        (alone,) = run_task(Task((run,)))
        reference = by_id[run.run_id]
        for key, value in alone.items():
            if key != "wall_seconds":
                assert same(value, reference[key]), (run.method, key)


def test_world_clones_are_bit_identical() -> None:
    config = load_world_config(arena="arena1")
    world = WorldBatch(config, 6, 3)
    observation, _ = world.reset(seeds=[0, 1, 2])
    geometry = ArenaGeometry.from_arena(config.arena)
    modular = next(r for r in expand(experiment_from(SMALL)) if r.method == "modular")
    robots = RobotBatch.for_worlds(robot_config(modular), geometry, [0, 1, 2], 6, dt=config.dt)
    for _ in range(200):
        observation, _ = world.step(robots.act(observation))
    a, b, part = world.clone(), world.clone(), world.clone([2, 0])
    twin = runtime_copy(robots, tables=True)
    rows = np.r_[12:18, 0:6]
    observation, other = a.observe(), b.observe()
    for _ in range(300):
        command = robots.act(observation)
        assert np.array_equal(command.linear, twin.act(other).linear)
        observation, _ = a.step(command)
        other, _ = b.step(command)
        sub, _ = part.step(Command(command.linear[rows], command.angular[rows], command.led[rows]))
        assert np.array_equal(observation.pose, other.pose)
        assert np.array_equal(observation.ranges, other.ranges)
        assert np.array_equal(observation.pose[rows], sub.pose)
    assert np.array_equal(a.pucks, b.pucks) and np.array_equal(a.delivered, b.delivered)
    assert np.array_equal(a.pucks[[2, 0]], part.pucks)


def test_runtime_copy_has_fresh_tables() -> None:
    config = load_world_config(arena="arena1")
    run = next(r for r in expand(experiment_from(SMALL)) if r.method == "modular")
    robots = RobotBatch.for_worlds(
        robot_config(run), ArenaGeometry.from_arena(config.arena), [5], 4, dt=config.dt
    )
    untouched = {k: v.copy() for k, v in robots.learner_arrays().items()}
    world = WorldBatch(config, 4, 1)
    observation, _ = world.reset(seeds=[5])
    for _ in range(300):
        observation, _ = world.step(robots.act(observation))
    fresh = runtime_copy(robots)
    assert fresh.streams.ticks == robots.streams.ticks == 300
    for name, array in fresh.runtime.items():
        assert np.array_equal(array, robots.runtime[name])
    for name, array in fresh.learner_arrays().items():
        assert np.array_equal(array, untouched[name])
