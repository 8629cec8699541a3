"""Invariants over long random runs (no collision avoidance: the worst case for physics).

Documented tolerances (docs/model.md, "World"): two robots may overlap by up to
2 * max_linear * dt / substeps (the closing distance of one physics step, 16.7
mm with the defaults) plus 4 mm of solver slack; a robot may press into a wall
by half of that bound. With physics.push (robots push each other until they
overlap by physics.push_depth, 2 mm) both bounds grow by push_depth. Sensing
stays exact while no overlap exceeds a radius.
"""

from __future__ import annotations

import numpy as np
import pytest

from sim_world import Command, WorldBatch, load_world_config
from swarm_contracts.configio import with_overrides


def forage_randomly(config, robots, worlds, ticks, seed):
    """Random walk at top speed; carriers head straight for their nearest base."""
    batch = WorldBatch(config, robots, worlds)
    observation, _ = batch.reset(seeds=[seed + w for w in range(worlds)])
    rng = np.random.default_rng(seed)
    rows = robots * worlds
    turn = np.zeros(rows)
    centres = config.arena.base_centres()
    speed = np.full(rows, config.robot.max_linear)
    for _ in range(ticks):
        pose = observation.pose
        gap = pose[:, None, :2] - centres[None]
        home = centres[(gap**2).sum(axis=2).argmin(axis=1)]
        goal = np.arctan2(home[:, 1] - pose[:, 1], home[:, 0] - pose[:, 0])
        homing = np.angle(np.exp(1j * (goal - pose[:, 2]))) / config.dt
        turn = np.where(rng.random(rows) < 0.1, rng.uniform(-3, 3, rows), turn)
        led = np.where(observation.carrying, 2, 1).astype(np.uint8)
        command = Command(speed, np.where(observation.carrying, homing, turn), led)
        previous = observation
        observation, events = batch.step(command)
        yield batch, previous, observation, events


def tolerances(config):
    """(robot-robot, robot-wall) overlap tolerances, m (module docstring)."""
    step = config.robot.max_linear * config.dt / config.physics.substeps
    robots = walls = 2 * step + 0.004
    walls /= 2
    if config.physics.push:
        # a pushed robot may be pressed one push depth deeper, into a robot or a wall
        robots += config.physics.push_depth
        walls += config.physics.push_depth
    return robots, walls


def check_invariants(config, robots, worlds, ticks, seed):
    side, radius = config.arena.side, config.body_radius
    robot_tolerance, wall_tolerance = tolerances(config)
    worst_overlap = worst_wall = 0.0
    deliveries = pickups = 0
    carried_since = np.full(robots * worlds, -1)  # tick of the pickup being carried
    for batch, before, after, events in forage_randomly(config, robots, worlds, ticks, seed):
        pucks = batch.pucks
        assert pucks.shape == (worlds, config.pucks.count, 2)
        rp = config.pucks.radius
        assert (pucks >= rp).all() and (pucks <= side - rp).all()
        for base in config.arena.bases:
            assert (np.hypot(*(pucks - base.centre).transpose(2, 0, 1)) >= base.radius + rp).all()
        xy = after.pose[:, :2]
        worst_wall = max(worst_wall, float((radius - np.minimum(xy, side - xy)).max()))
        per_world = xy.reshape(worlds, robots, 2)
        gaps = np.linalg.norm(per_world[:, :, None] - per_world[:, None], axis=3)
        gaps += np.eye(robots) * 9.0
        worst_overlap = max(worst_overlap, float(2 * radius - gaps.min()))
        # A puck is picked up by a free robot and delivered at most once, by its carrier.
        assert not (events.picked_up & before.carrying).any()
        assert not (events.delivered & ~before.carrying).any()
        assert not (events.picked_up & events.delivered).any()
        assert (after.carrying == (before.carrying & ~events.delivered) | events.picked_up).all()
        assert (carried_since[events.delivered] >= 0).all()
        carried_since[events.delivered] = -1
        carried_since[events.picked_up] = after.tick
        assert ((carried_since >= 0) == after.carrying).all()
        pickups += int(events.picked_up.sum())
        deliveries += int(events.delivered.sum())
        kinds = [r.kind for r in events.records]
        assert kinds.count("pickup") == events.picked_up.sum()
        assert kinds.count("delivery") == events.delivered.sum()
    assert batch.delivered.sum() == deliveries
    assert deliveries > 0 and pickups >= deliveries
    assert worst_overlap < robot_tolerance, worst_overlap
    assert worst_wall < wall_tolerance, worst_wall
    assert robot_tolerance < radius  # the sensing's assumption holds


@pytest.mark.parametrize("arena", ["arena1", "arena2", "arena3"])
def test_invariants_short(arena):
    check_invariants(load_world_config(arena=arena), 24, 2, 600, seed=3)


READINGS = {
    "push": {"physics.push": True},
    "argos": {"sensor.model": "argos"},
    "scaled-push": {"body_scale": 2.6165, "physics.push": True},
}


@pytest.mark.parametrize("reading", sorted(READINGS))
@pytest.mark.parametrize("arena", ["arena1", "arena2"])
def test_invariants_short_under_each_reading(arena, reading):
    config = with_overrides(load_world_config(arena=arena), READINGS[reading])
    check_invariants(config, 24, 2, 600, seed=3)


@pytest.mark.slow
@pytest.mark.parametrize("arena", ["arena1", "arena2", "arena3"])
def test_invariants_long_crowded(arena):
    config = load_world_config(arena=arena)
    check_invariants(config, 36, 4, 6000, seed=11)
    check_invariants(config, 100, 1, 3000, seed=12)


@pytest.mark.slow
@pytest.mark.parametrize("arena", ["arena1", "arena2", "arena3"])
def test_invariants_long_crowded_pushing(arena):
    for reading in ("push", "scaled-push"):
        config = with_overrides(load_world_config(arena=arena), READINGS[reading])
        check_invariants(config, 36, 2, 6000, seed=11)
    pushing = with_overrides(load_world_config(arena=arena), READINGS["push"])
    check_invariants(pushing, 100, 1, 3000, seed=12)


@pytest.mark.parametrize("push", [False, True])
def test_a_robot_pushes_a_stopped_one_only_with_push(push):
    config = with_overrides(load_world_config(), {"physics.push": push})
    world = WorldBatch(config, 2, 1)
    gap = 2 * config.body_radius + 0.001
    world.reset(seeds=[0], options={"poses": [[0.2, 0.6, 0.0], [0.2 + gap, 0.6, 0.0]]})
    for _ in range(20):  # 2 s, the rear robot at top speed, the front one stopped
        command = Command(np.array([0.25, 0.0]), np.zeros(2), np.ones(2, dtype=np.uint8))
        observation, _ = world.step(command)
    moved = observation.pose[1, 0] - (0.2 + gap)
    # pushed at about a quarter of the pusher's speed (docs/model.md); held back, hardly
    assert (moved > 0.1) if push else (moved < 0.02), moved
