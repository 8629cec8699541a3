"""The robot core, unchanged, on the paper's simulator (world.backend: argos).

Every method of the registry drives its own ARGoS world (one worker process
each) for two simulated minutes; the modular method delivers pucks. Needs the
argos backend's extension (marker ``argos``).
"""

from __future__ import annotations

import numpy as np
import pytest

from sim_world import Command, load_world_config
from sim_world.backend import make_world_batch
from sim_world.config import with_world_overrides
from swarm_contracts.configio import with_overrides
from swarm_rl import registry
from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch

pytestmark = pytest.mark.argos

ROBOTS = 8
TICKS = 1200  # two minutes at 10 Hz


def test_every_method_runs_unchanged_on_argos_and_modular_delivers():
    config = with_world_overrides(load_world_config(arena="arena1"), {"backend": "argos"})
    methods = registry.names()
    world = make_world_batch(config, ROBOTS, len(methods))
    seeds = [11 + w for w in range(len(methods))]
    geometry = ArenaGeometry.from_arena(config.arena)
    configs = [with_overrides(RobotConfig(), {"method.name": m}) for m in methods]
    robots = [
        RobotBatch.for_worlds(c, geometry, [s], ROBOTS, dt=config.dt)
        for c, s in zip(configs, seeds, strict=True)
    ]
    observation, _ = world.reset(seeds=seeds)
    rows = [slice(w * ROBOTS, (w + 1) * ROBOTS) for w in range(len(methods))]
    pickups = np.zeros(len(methods), dtype=int)
    for _ in range(TICKS):
        commands = [r.act(observation.select(row)) for r, row in zip(robots, rows, strict=True)]
        observation, events = world.step(Command.concatenate(commands))
        pickups += events.picked_up.reshape(len(methods), ROBOTS).sum(axis=1)
    delivered = dict(zip(methods, world.delivered.sum(axis=1).tolist(), strict=True))
    for w, method in enumerate(methods):
        counters = robots[w].counters()
        assert counters.completed.sum() > 0, f"{method}: no collision stage ended on ARGoS"
        assert pickups[w] > 0, f"{method} picked up nothing on ARGoS"
    assert delivered["modular"] > 0, f"modular delivered nothing on ARGoS: {delivered}"
    world.close()
