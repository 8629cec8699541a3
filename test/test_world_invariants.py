"""Invariants over long random runs (no collision avoidance: the worst case for physics).

Documented tolerances (docs/model.md, "World"): two robots may overlap by up to
2 * max_linear * dt / substeps (the closing distance of one physics step, 16.7
mm with the defaults) plus 4 mm of solver slack; a robot may press into a wall
by half of that bound. Sensing stays exact while no overlap exceeds a radius.
"""

from __future__ import annotations

import numpy as np
import pytest

from sim_world import Command, WorldBatch, load_world_config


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


def check_invariants(config, robots, worlds, ticks, seed):
    side, radius = config.arena.side, config.robot.radius
    step = config.robot.max_linear * config.dt / config.physics.substeps
    robot_tolerance = 2 * step + 0.004
    wall_tolerance = robot_tolerance / 2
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


@pytest.mark.slow
@pytest.mark.parametrize("arena", ["arena1", "arena2", "arena3"])
def test_invariants_long_crowded(arena):
    config = load_world_config(arena=arena)
    check_invariants(config, 36, 4, 6000, seed=11)
    check_invariants(config, 100, 1, 3000, seed=12)
