"""One seed, one run: bit-identical in-process, across processes, single vs batched."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from sim_world import Command, World, WorldBatch, load_world_config
from swarm_contracts.configio import with_overrides

# Run in this process and in fresh interpreters: a digest of every array the
# world returns over a random-walk run (the controller's own stream is fixed).
DIGEST = """
import hashlib
import numpy as np
from sim_world import Command, World, load_world_config

def digest(arena, robots, seed, ticks):
    world = World(load_world_config(arena=arena), robots)
    observation, _ = world.reset(seed=seed)
    rng = np.random.default_rng(1000 + seed)
    h = hashlib.sha256()
    for _ in range(ticks):
        command = Command(
            rng.uniform(-0.1, 0.3, robots), rng.uniform(-3, 3, robots),
            rng.integers(0, 4, robots).astype(np.uint8),
        )
        observation, events = world.step(command)
        for array in (observation.pose, observation.ranges, observation.kinds,
                      observation.neighbour_heading, observation.neighbour_state,
                      observation.carrying, events.picked_up, events.delivered,
                      events.delivered_base, world.pucks):
            h.update(np.ascontiguousarray(array).tobytes())
        h.update(repr(events.records).encode())
    return h.hexdigest()
"""


def local_digest(*args):
    namespace: dict = {}
    exec(DIGEST, namespace)
    return namespace["digest"](*args)


def run(world, commands):
    out = []
    for command in commands:
        observation, events = world.step(command)
        out.append((observation, events))
    return out


def random_commands(rows, ticks, seed):
    rng = np.random.default_rng(seed)
    return [
        Command(
            rng.uniform(-0.1, 0.3, rows),
            rng.uniform(-3, 3, rows),
            rng.integers(0, 4, rows).astype(np.uint8),
        )
        for _ in range(ticks)
    ]


def assert_same(a, b):
    for (oa, ea), (ob, eb) in zip(a, b, strict=True):
        for name in ("pose", "ranges", "kinds", "neighbour_state", "carrying"):
            np.testing.assert_array_equal(getattr(oa, name), getattr(ob, name))
        np.testing.assert_array_equal(oa.neighbour_heading, ob.neighbour_heading)
        assert oa.tick == ob.tick
        np.testing.assert_array_equal(ea.picked_up, eb.picked_up)
        np.testing.assert_array_equal(ea.delivered_base, eb.delivered_base)
        assert ea.records == eb.records


def test_two_runs_in_one_process_are_bit_identical():
    config = load_world_config(arena="arena1")
    commands = random_commands(16, 400, 0)
    world = World(config, 16)
    world.reset(seed=42)
    first = run(world, commands)
    world.reset(seed=42)  # the same object, reset
    second = run(world, commands)
    other = World(config, 16)  # a fresh object
    other.reset(seed=42)
    third = run(other, commands)
    assert_same(first, second)
    assert_same(first, third)
    assert sum(len(e.records) for _, e in first) > 0  # the run does something
    other.reset(seed=43)
    different = run(other, commands[:5])
    assert not np.array_equal(different[-1][0].pose, first[4][0].pose)


def test_separate_processes_give_the_same_run(source_env):
    args = ("arena3", 12, 7, 300)
    code = DIGEST + f"\nprint(digest{args!r})\n"
    digests = {
        subprocess.run(
            [sys.executable, "-c", code], env=source_env, check=True, capture_output=True,
            text=True, timeout=300,
        ).stdout.strip()
        for _ in range(2)
    }  # fmt: skip
    assert digests == {local_digest(*args)}


READINGS = [
    {},
    {"sensor.model": "sector"},
    {"physics.push": False},
    {"body_scale": 2.6165},
    {"body_scale": 2.6165, "sensor.model": "sector", "physics.push": False},
]


def _name(readings):
    return ",".join(f"{k}={v}" for k, v in readings.items()) or "default"


@pytest.mark.parametrize("readings", READINGS, ids=_name)
def test_world_w_of_a_batch_is_the_single_world_with_its_seed(readings):
    config = with_overrides(load_world_config(arena="arena2"), readings)
    seeds = [5, 0, 9]
    batch = WorldBatch(config, 10, 3)
    batch.reset(seeds=seeds)
    commands = random_commands(30, 200, 1)
    together = run(batch, commands)
    for w, seed in enumerate(seeds):
        world = World(config, 10)
        world.reset(seed=seed)
        rows = slice(10 * w, 10 * (w + 1))
        alone = run(
            world, [Command(c.linear[rows], c.angular[rows], c.led[rows]) for c in commands]
        )
        for (ob, eb), (oa, ea) in zip(together, alone, strict=True):
            np.testing.assert_array_equal(ob.pose[rows], oa.pose)
            np.testing.assert_array_equal(ob.ranges[rows], oa.ranges)
            np.testing.assert_array_equal(ob.neighbour_state[rows], oa.neighbour_state)
            np.testing.assert_array_equal(eb.picked_up[rows], ea.picked_up)
            np.testing.assert_array_equal(eb.delivered_base[rows], ea.delivered_base)
            np.testing.assert_array_equal(ob.kinds[rows], oa.kinds)
            np.testing.assert_array_equal(ob.neighbour_heading[rows], oa.neighbour_heading)
        np.testing.assert_array_equal(batch.pucks[w], world.pucks)


@pytest.mark.parametrize("readings", READINGS[1:], ids=_name)
def test_each_reading_gives_bit_identical_reruns_and_differs_from_the_default(readings):
    base = load_world_config(arena="arena1")
    config = with_overrides(base, readings)
    commands = random_commands(16, 150, 3)
    runs = []
    for cfg in (config, config, base):
        world = World(cfg, 16)
        world.reset(seed=4)
        runs.append(run(world, commands))
    assert_same(runs[0], runs[1])
    pairs = zip(runs[0], runs[2], strict=True)
    assert any(not np.array_equal(a.ranges, b.ranges) for (a, _), (b, _) in pairs)


def test_threaded_batch_physics_gives_the_same_run():
    config = load_world_config(arena="arena1")
    threaded = with_overrides(config, {"physics.threads": 2})
    commands = random_commands(4 * 12, 150, 2)
    runs = []
    for cfg in (config, threaded):
        batch = WorldBatch(cfg, 12, 4)
        batch.reset(seeds=[1, 2, 3, 4])
        runs.append(run(batch, commands))
    assert_same(*runs)
