"""Sector sensing equals a plain brute-force ray sweep on random configurations.

The reference below shares no code with sim_world.sensing: it casts many rays
across each sector, intersects every ray with every wall line and every other
robot's disc with the textbook formulas, and keeps the nearest hit. Both
sector edges are among the rays, so the only error of the sweep is the
spacing of the rays inside the sector (well under the tolerance used).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_world import KIND_NONE, KIND_ROBOT, KIND_WALL, Command, World, load_world_config
from sim_world.sensing import SensorModel
from swarm_contracts.configio import with_overrides

RAYS = 721  # per sector, edges included
TOL = 1e-6  # m


def ray_hit_disc(px, py, ux, uy, cx, cy, radius):
    """Distances along unit rays (ux, uy) from (px, py) to a disc's boundary, inf if missed."""
    ox, oy = cx - px, cy - py
    along = ux * ox + uy * oy
    disc = along * along - (ox * ox + oy * oy - radius * radius)
    t = along - np.sqrt(np.where(disc >= 0, disc, 0.0))
    return np.where((disc >= 0) & (t >= 0), t, np.inf)


def ray_hit_walls(px, py, ux, uy, side):
    """Distances along unit rays from (px, py) to the square's walls (the first one hit)."""
    best = np.full_like(ux, np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        for wall, (pos, dirn) in enumerate([(px, ux), (py, uy)] * 2):
            target = side if wall < 2 else 0.0
            t = (target - pos) / dirn
            best = np.where((t > 0) & np.isfinite(t), np.minimum(best, t), best)
    return best


def brute_force(xy, theta, led, side, radius, range_max, half_width):
    """Reference readings: (ranges, kinds, heading, state), each (N, 8)."""
    n = len(xy)
    ranges = np.full((n, 8), np.inf)
    kinds = np.zeros((n, 8), dtype=int)
    heading = np.full((n, 8), np.nan)
    state = np.zeros((n, 8), dtype=int)
    margin = np.zeros((n, 8))  # how far the nearest robot and wall hits are apart
    for a in range(n):
        px, py = xy[a]
        for k in range(8):
            centre = theta[a] + k * math.pi / 4
            angles = np.linspace(centre - half_width, centre + half_width, RAYS)
            ux, uy = np.cos(angles), np.sin(angles)
            wall = ray_hit_walls(px, py, ux, uy, side).min()
            robot, nearest = np.inf, -1
            for b in range(n):
                if b != a:
                    t = ray_hit_disc(px, py, ux, uy, xy[b, 0], xy[b, 1], radius).min()
                    if t < robot:
                        robot, nearest = t, b
            margin[a, k] = abs(robot - wall)
            hit = min(robot, wall) - radius
            if hit <= range_max:
                ranges[a, k] = max(hit, 0.0)
                if robot <= wall:
                    kinds[a, k] = KIND_ROBOT
                    rel = theta[nearest] - theta[a]
                    heading[a, k] = math.atan2(math.sin(rel), math.cos(rel))
                    state[a, k] = led[nearest]
                else:
                    kinds[a, k] = KIND_WALL
    return ranges, kinds, heading, state, margin


def random_configuration(rng, n, side, radius):
    """Robots at random, some pressed against walls, some touching each other."""
    xy = []
    while len(xy) < n:
        roll = rng.random()
        if roll < 0.25:  # touching a wall (or two, in a corner)
            p = rng.uniform(radius, side - radius, 2)
            p[rng.integers(2)] = radius if rng.random() < 0.5 else side - radius
            if rng.random() < 0.2:
                p[:] = [radius, side - radius]
        elif roll < 0.5 and xy:  # touching another robot
            angle = rng.uniform(-math.pi, math.pi)
            p = np.asarray(xy[rng.integers(len(xy))]) + 2 * radius * np.array(
                [math.cos(angle), math.sin(angle)]
            )
        else:
            p = rng.uniform(radius, side - radius, 2)
        inside = (p >= radius - 1e-12).all() and (p <= side - radius + 1e-12).all()
        apart = all(np.hypot(*(p - q)) >= 2 * radius - 1e-9 for q in xy)
        if inside and apart:
            xy.append(p)
    theta = rng.uniform(-math.pi, math.pi, n)
    led = rng.integers(0, 4, n)
    return np.array(xy), theta, led


def assert_matches(sensed, reference):
    ranges, kinds, heading, state, margin = reference
    finite = np.isfinite(ranges)
    assert (np.isfinite(sensed.ranges) == finite).all()
    np.testing.assert_allclose(sensed.ranges[finite], ranges[finite], atol=TOL, rtol=0)
    clear = margin > 10 * TOL  # where robot and wall hits nearly tie, either kind is right
    np.testing.assert_array_equal(sensed.kinds[clear], kinds[clear])
    robot = clear & (kinds == KIND_ROBOT)
    np.testing.assert_allclose(sensed.neighbour_heading[robot], heading[robot], atol=1e-9)
    np.testing.assert_array_equal(sensed.neighbour_state[robot], state[robot])
    assert np.isnan(sensed.neighbour_heading[sensed.kinds != KIND_ROBOT]).all()
    assert (sensed.neighbour_state[sensed.kinds != KIND_ROBOT] == 0).all()
    assert (sensed.kinds[~finite] == KIND_NONE).all()


@pytest.mark.parametrize("seed", range(6))
def test_sensor_model_matches_brute_force(seed):
    config = load_world_config(arena="arena1")
    rng = np.random.default_rng(seed)
    side, radius = config.arena.side, config.robot.radius
    n = 18 if seed < 3 else 30
    xy, theta, led = random_configuration(rng, n, side, radius)
    half_width = config.sensor.half_width if seed % 2 == 0 else math.radians(30.0)
    model = SensorModel(1, n, side, radius, config.sensor.range_max, half_width)
    sensed = model.sense(xy, theta, led.astype(np.uint8))
    reference = brute_force(xy, theta, led, side, radius, config.sensor.range_max, half_width)
    assert_matches(sensed, reference)
    # The configurations do exercise both kinds at close range.
    assert (sensed.kinds == KIND_ROBOT).any() and (sensed.kinds == KIND_WALL).any()
    assert (sensed.ranges < 1e-9).any()  # touching robots or walls read zero


def test_batched_sensing_matches_each_world_alone():
    config = load_world_config(arena="arena1")
    side, radius, reach = config.arena.side, config.robot.radius, config.sensor.range_max
    rng = np.random.default_rng(7)
    worlds = [random_configuration(rng, 12, side, radius) for _ in range(3)]
    xy = np.concatenate([w[0] for w in worlds])
    theta = np.concatenate([w[1] for w in worlds])
    led = np.concatenate([w[2] for w in worlds]).astype(np.uint8)
    hw = config.sensor.half_width
    batch = SensorModel(3, 12, side, radius, reach, hw).sense(xy, theta, led)
    for w, (wxy, wtheta, wled) in enumerate(worlds):
        alone = SensorModel(1, 12, side, radius, reach, hw).sense(
            wxy, wtheta, wled.astype(np.uint8)
        )
        rows = slice(12 * w, 12 * (w + 1))
        np.testing.assert_array_equal(batch.ranges[rows], alone.ranges)
        np.testing.assert_array_equal(batch.kinds[rows], alone.kinds)
        np.testing.assert_array_equal(batch.neighbour_state[rows], alone.neighbour_state)
        np.testing.assert_array_equal(batch.neighbour_heading[rows], alone.neighbour_heading)


def test_world_observation_matches_brute_force_after_driving():
    config = with_overrides(load_world_config(arena="arena2"), {"sensor.model": "sector"})
    world = World(config, 24)
    world.reset(seed=5)
    rng = np.random.default_rng(0)
    for _ in range(60):  # crowd into the corner base, so robots touch
        pose = world.pose
        goal = np.arctan2(0.1 - pose[:, 1], 0.1 - pose[:, 0])
        turn = np.angle(np.exp(1j * (goal - pose[:, 2]))) / config.dt
        led = rng.integers(0, 4, 24).astype(np.uint8)
        observation, _ = world.step(Command(np.full(24, 0.25), turn, led))
    pose = observation.pose
    reference = brute_force(
        pose[:, :2], pose[:, 2], led, config.arena.side, config.robot.radius,
        config.sensor.range_max, config.sensor.half_width,
    )  # fmt: skip
    assert_matches(observation, reference)


def test_clamp_below_min_reads_near_objects_at_the_minimum():
    config = load_world_config(arena="arena1")
    xy = np.array([[0.5, 0.5], [0.5 + 2 * config.robot.radius + 0.01, 0.5]])
    args = (1, 2, config.arena.side, config.robot.radius, config.sensor.range_max)
    theta, led = np.zeros(2), np.zeros(2, dtype=np.uint8)
    exact = SensorModel(*args, config.sensor.half_width).sense(xy, theta, led)
    clamped = SensorModel(*args, config.sensor.half_width, 0.07, True).sense(xy, theta, led)
    assert exact.ranges[0, 0] == pytest.approx(0.01)
    assert clamped.ranges[0, 0] == 0.07
    assert clamped.kinds[0, 0] == KIND_ROBOT
