"""Pickup, respawn and drop rules on scripted scenarios."""

from __future__ import annotations

import numpy as np
import pytest

from sim_world import Command, World, WorldBatch, load_world_config
from sim_world.placement import free_puck_spot


def drive(world, linear, angular=0.0, led=0):
    n = world.robots
    return world.step(
        Command(np.full(n, float(linear)), np.full(n, float(angular)), np.full(n, led, np.uint8))
    )


def spread_pucks(config, first):
    """`first`, then the other pucks along the bottom and right walls, out of every base
    and away from the robots' paths in these scenarios."""
    rest = [(0.1 + 0.105 * j, 0.06) for j in range(11)]
    rest += [(1.15, 0.17 + 0.105 * j) for j in range(8)]
    assert config.pucks.count == 1 + len(rest)
    return np.array([first, *rest])


def test_pickup_on_reaching_the_puck_and_respawn_at_a_free_spot():
    config = load_world_config(arena="arena1")
    world = World(config, 1)
    pucks = spread_pucks(config, (0.39, 0.3))
    world.reset(seed=0, options={"poses": [[0.3, 0.3, 0.0]], "pucks": pucks})
    # 0.09 m to go at 0.025 m per tick: not within 0.05 m after one tick, within after two.
    observation, events = drive(world, 0.25)
    assert not events.picked_up.any() and not observation.carrying[0]
    observation, events = drive(world, 0.25)
    assert events.picked_up[0] and observation.carrying[0]
    assert [e.kind for e in events.records] == ["pickup"]
    record = events.records[0]
    assert (record.tick, record.robot, record.base) == (2, 0, -1)
    assert (record.x, record.y) == pytest.approx((0.39, 0.3))
    now = world.pucks
    assert now.shape == (config.pucks.count, 2)
    np.testing.assert_array_equal(now[1:], pucks[1:])  # the others stay put
    new = now[0]
    assert not np.allclose(new, (0.39, 0.3))
    rp = config.pucks.radius
    assert rp <= new.min() and new.max() <= config.arena.side - rp
    base = config.arena.bases[0]
    assert np.hypot(*(new - base.centre)) >= base.radius + rp
    assert np.hypot(*(now[1:] - new).T).min() >= 2 * rp
    assert np.hypot(*(new - observation.pose[0, :2])) >= rp + config.robot.radius


def test_a_carrying_robot_picks_nothing_up_and_delivers_once_in_the_base():
    config = load_world_config(arena="arena1")
    world = World(config, 1)
    centre = config.arena.bases[0].centre
    # Start left of the base with a puck on the way; carry it through the base.
    pucks = spread_pucks(config, (0.33, centre[1]))
    start = [[0.3, centre[1], 0.0]]
    world.reset(seed=1, options={"poses": start, "pucks": pucks})
    _, events = drive(world, 0.25)
    assert events.picked_up[0]
    second = world.pucks[0]
    ticks_in_base = []
    for _ in range(40):
        before = world.pucks
        observation, events = drive(world, 0.25)
        np.testing.assert_array_equal(world.pucks, before)  # carrying: no more pickups
        inside = np.hypot(*(observation.pose[0, :2] - centre)) < config.arena.bases[0].radius
        if events.delivered[0]:
            ticks_in_base.append(observation.tick)
            assert inside and events.delivered_base[0] == 0
            assert not observation.carrying[0]
            assert [e.kind for e in events.records] == ["delivery"]
        else:
            assert events.delivered_base[0] == -1
        if observation.pose[0, 0] > centre[0] + 0.2:
            break
    assert len(ticks_in_base) == 1  # delivered on entering, and only once
    assert world.delivered.tolist() == [1]
    assert not np.allclose(second, (0.33, centre[1]))


def test_arena3_each_base_keeps_its_own_tally():
    config = load_world_config(arena="arena3")
    world = World(config, 2)
    (x0, y0), (x1, y1) = (b.centre for b in config.arena.bases)
    pucks = spread_pucks(config, (0.68, 0.55))
    pucks[1] = (0.68, 0.75)
    # Each robot picks a puck up at once, then heads for its own base.
    poses = [[0.62, 0.55, 0.0], [0.62, 0.75, 0.0]]
    world.reset(seed=2, options={"poses": poses, "pucks": pucks})
    observation, events = drive(world, 0.25)
    assert events.picked_up.tolist() == [True, True]
    goals = np.array([[x0, y0], [x1, y1]])
    delivered = np.full(2, -1)
    for _ in range(80):
        pose = observation.pose
        goal = np.arctan2(goals[:, 1] - pose[:, 1], goals[:, 0] - pose[:, 0])
        turn = np.angle(np.exp(1j * (goal - pose[:, 2]))) / config.dt
        observation, events = world.step(Command(np.full(2, 0.2), turn, np.zeros(2, np.uint8)))
        delivered = np.where(events.delivered, events.delivered_base, delivered)
    assert delivered.tolist() == [0, 1]
    assert world.delivered.tolist() == [1, 1]


def test_two_robots_reaching_one_puck_the_lower_row_gets_it():
    config = load_world_config(arena="arena1")
    world = World(config, 2)
    pucks = spread_pucks(config, (0.4, 0.3))
    poses = [[0.4, 0.3 - 0.07, np.pi / 2], [0.4, 0.3 + 0.07, -np.pi / 2]]
    world.reset(seed=3, options={"poses": poses, "pucks": pucks})
    observation, events = drive(world, 0.25)
    assert events.picked_up.tolist() == [True, False]
    assert observation.carrying.tolist() == [True, False]


def test_respawn_is_uniform_over_the_free_floor():
    config = load_world_config(arena="arena2")
    rng = np.random.default_rng(11)
    spots = np.array(
        [free_puck_spot(config, rng, np.empty((0, 2)), np.empty((0, 2))) for _ in range(4000)]
    )
    side, rp = config.arena.side, config.pucks.radius
    base = config.arena.bases[0]
    assert (np.hypot(*(spots - base.centre).T) >= base.radius + rp).all()
    # Four quadrants of the allowed square; the lower-left one loses the base's share.
    mid = side / 2
    counts = np.array(
        [
            ((spots[:, 0] < mid) & (spots[:, 1] < mid)).sum(),
            ((spots[:, 0] >= mid) & (spots[:, 1] < mid)).sum(),
            ((spots[:, 0] < mid) & (spots[:, 1] >= mid)).sum(),
            ((spots[:, 0] >= mid) & (spots[:, 1] >= mid)).sum(),
        ]
    )
    quadrant = (mid - rp) ** 2
    areas = np.array([quadrant - blocked_area(config), quadrant, quadrant, quadrant])
    expected = len(spots) * areas / areas.sum()
    chi2 = (((counts - expected) ** 2) / expected).sum()
    assert chi2 < 16.3  # p = 0.001 for 3 degrees of freedom


def blocked_area(config, samples=400):
    """Area of the lower-left allowed quadrant excluded by arena2's base (midpoint rule)."""
    side, rp = config.arena.side, config.pucks.radius
    base = config.arena.bases[0]
    edges = np.linspace(rp, side / 2, samples + 1)
    mids = (edges[:-1] + edges[1:]) / 2
    gx, gy = np.meshgrid(mids, mids)
    cell = (edges[1] - edges[0]) ** 2
    near = np.hypot(gx - base.centre[0], gy - base.centre[1]) < base.radius + rp
    return near.sum() * cell


def test_pucks_never_start_in_a_base_or_under_a_robot():
    for arena in ("arena1", "arena2", "arena3"):
        config = load_world_config(arena=arena)
        batch = WorldBatch(config, 36, 4)
        observation, _ = batch.reset(seeds=[0, 1, 2, 3])
        for w in range(4):
            pucks = batch.pucks[w]
            robots = observation.pose[36 * w : 36 * (w + 1), :2]
            rp = config.pucks.radius
            for base in config.arena.bases:
                assert (np.hypot(*(pucks - base.centre).T) >= base.radius + rp).all()
            gaps = np.hypot(*(pucks[:, None] - robots[None]).transpose(2, 0, 1))
            assert gaps.min() >= rp + config.robot.radius
            pair = np.hypot(*(pucks[:, None] - pucks[None]).transpose(2, 0, 1))
            assert (pair + np.eye(len(pucks)) * 9).min() >= 2 * rp
