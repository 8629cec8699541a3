"""The robot core driving the real world (sim_world): every method forages in every arena."""

from __future__ import annotations

import numpy as np
import pytest

from sim_world import Command, WorldBatch, load_world_config
from swarm_contracts.configio import with_overrides
from swarm_rl import registry
from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch

ROBOTS = 8
MINUTES = 3
VARIANTS = [(m, {}) for m in registry.names()] + [
    ("modular", {"method.state": "extended"}),
    ("modular", {"council.sigma_unit": "step"}),
]


def methods_side_by_side(arena: str, ticks: int, seed: int = 1):
    """One world per method in one WorldBatch (rows world-major), one RobotBatch per method."""
    world_config = load_world_config(arena=arena)
    geometry = ArenaGeometry.from_arena(world_config.arena)
    world = WorldBatch(world_config, ROBOTS, len(VARIANTS))
    seeds = [seed + w for w in range(len(VARIANTS))]
    robots = [
        RobotBatch.for_worlds(
            with_overrides(RobotConfig(), {"method.name": m, **over}),
            geometry,
            [s],
            ROBOTS,
            dt=world_config.dt,
        )
        for (m, over), s in zip(VARIANTS, seeds, strict=True)
    ]
    obs, _ = world.reset(seeds=seeds)
    return world, robots, obs


def step_all(world, robots, obs):
    rows = [slice(w * ROBOTS, (w + 1) * ROBOTS) for w in range(len(robots))]
    commands = [r.act(obs.select(row)) for r, row in zip(robots, rows, strict=True)]
    return world.step(Command.concatenate(commands))


@pytest.mark.parametrize("arena", ["arena1", "arena2", "arena3"])
def test_every_method_delivers_pucks_in_every_arena(arena):
    world, robots, obs = methods_side_by_side(arena, 0)
    initial = [{k: v.copy() for k, v in r.learner_arrays().items()} for r in robots]
    for _ in range(MINUTES * 600):
        obs, _events = step_all(world, robots, obs)
    delivered = world.delivered.sum(axis=1)
    for w, (method, over) in enumerate(VARIANTS):
        name = f"{method} {over}"
        counters = robots[w].counters()
        assert delivered[w] > 0, f"{name} delivered nothing in {arena}"
        assert counters.completed.sum() > 10, f"{name}: too few stages in {arena}"
        for table, before in initial[w].items():
            after = robots[w].learner_arrays()[table]
            if table in ("values", "counts"):
                assert not np.array_equal(before, after), f"{name}: {table} never changed"


def test_learning_then_evaluation_freezes_the_tables():
    world, robots, obs = methods_side_by_side("arena1", 0, seed=7)
    for _ in range(1200):
        obs, _ = step_all(world, robots, obs)
    for r in robots:
        r.learning = False
        r.reset_counters()
    frozen = [{k: v.copy() for k, v in r.learner_arrays().items()} for r in robots]
    start = world.delivered.sum(axis=1)
    for _ in range(600):
        obs, _ = step_all(world, robots, obs)
    for r, tables in zip(robots, frozen, strict=True):
        assert r.counters().completed.sum() > 0
        for name, before in tables.items():
            assert np.array_equal(before, r.learner_arrays()[name]), (r.config.method.name, name)
    assert (world.delivered.sum(axis=1) >= start).all()


def test_save_load_continue_in_the_world_gives_the_same_future(tmp_path):
    world_config = load_world_config(arena="arena3")
    geometry = ArenaGeometry.from_arena(world_config.arena)
    config = RobotConfig()
    worlds = [WorldBatch(world_config, ROBOTS, 1) for _ in range(2)]
    robots = [
        RobotBatch.for_worlds(config, geometry, [3], ROBOTS, dt=world_config.dt) for _ in range(2)
    ]
    obs = [w.reset(seeds=[3])[0] for w in worlds]
    for _ in range(700):
        obs = [w.step(r.act(o))[0] for w, r, o in zip(worlds, robots, obs, strict=True)]
    robots[1].save(tmp_path / "run.npz")
    robots[1] = RobotBatch.for_worlds(config, geometry, [3], ROBOTS, dt=world_config.dt)
    robots[1].load(tmp_path / "run.npz")
    for _ in range(700):
        obs = [w.step(r.act(o))[0] for w, r, o in zip(worlds, robots, obs, strict=True)]
        assert np.array_equal(obs[0].pose, obs[1].pose)
    assert np.array_equal(
        robots[0].learner_arrays()["values"], robots[1].learner_arrays()["values"]
    )
    assert robots[0].counters().completed.sum() > 50
