"""The ARGoS-Krembot sensor model equals a plain brute-force reference.

The reference shares no code with sim_world.argos_sensing: the ray is the
textbook ray-disc / ray-wall intersection (from test_world_sensing), and an
LED's visibility is decided in 3-D by solving the camera-to-LED segment
against each body's infinite cylinder and checking the heights where it is
inside, rather than by the compiled model's 2-D distance to a sub-segment.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_world_sensing import random_configuration, ray_hit_disc, ray_hit_walls

from sim_world import KIND_NONE, KIND_ROBOT, KIND_WALL, Command, WorldBatch, load_world_config
from sim_world.argos_sensing import BODY_HEIGHT, CAMERA_HEIGHT, LED_HEIGHT, LED_RING
from sim_world.sensing import SensorModel
from swarm_contracts.configio import with_overrides

TOL = 1e-9


def segment_enters_cylinder(start, end, centre, radius, height):
    """Does the 3-D segment start -> end pass through the upright cylinder?"""
    d = end - start
    ox, oy = start[0] - centre[0], start[1] - centre[1]
    a = d[0] ** 2 + d[1] ** 2
    b = 2 * (ox * d[0] + oy * d[1])
    c = ox**2 + oy**2 - radius**2
    disc = b * b - 4 * a * c
    if a == 0 or disc <= 0:
        return False
    t0, t1 = (-b - math.sqrt(disc)) / (2 * a), (-b + math.sqrt(disc)) / (2 * a)
    t0, t1 = max(t0, 0.0), min(t1, 1.0)
    if t0 >= t1:
        return False
    # z falls along the segment: lowest at t1
    return start[2] + t1 * d[2] < height


def reference(xy, theta, led, side, radius, range_max, half_width):
    n = len(xy)
    ranges = np.full((n, 8), np.inf)
    kinds = np.zeros((n, 8), dtype=int)
    heading = np.full((n, 8), np.nan)
    state = np.zeros((n, 8), dtype=int)
    camera_range = range_max + 1.5 * radius
    for a in range(n):
        best = [(np.inf, -1)] * 8
        camera = np.array([*xy[a], CAMERA_HEIGHT * radius])
        for b in range(n):
            if b == a:
                continue
            for j in range(8):
                angle = theta[b] + j * math.pi / 4
                led_xy = xy[b] + LED_RING * radius * np.array([math.cos(angle), math.sin(angle)])
                distance = float(np.hypot(*(led_xy - xy[a])))
                if distance >= camera_range:
                    continue
                point = np.array([*led_xy, LED_HEIGHT * radius])
                if any(
                    segment_enters_cylinder(camera, point, xy[o], radius, BODY_HEIGHT * radius)
                    for o in range(n)
                    if o != a
                ):
                    continue
                bearing = math.atan2(*(led_xy - xy[a])[::-1]) - theta[a]
                for k in range(8):
                    off = math.remainder(bearing - k * math.pi / 4, 2 * math.pi)
                    if abs(off) <= half_width and distance < best[k][0]:
                        best[k] = (distance, b)
        for k in range(8):
            axis = theta[a] + k * math.pi / 4
            ux, uy = np.array([math.cos(axis)]), np.array([math.sin(axis)])
            px, py = xy[a] + radius * np.array([ux[0], uy[0]])
            hit = ray_hit_walls(px, py, ux, uy, side)[0]
            for b in range(n):
                if b != a:
                    hit = min(hit, ray_hit_disc(px, py, ux, uy, *xy[b], radius)[0])
            if hit <= range_max:
                ranges[a, k] = hit
                seen = best[k][1]
                kinds[a, k] = KIND_ROBOT if seen >= 0 else KIND_WALL
                if seen >= 0:
                    heading[a, k] = math.remainder(theta[seen] - theta[a], 2 * math.pi)
                    state[a, k] = led[seen]
    return ranges, kinds, heading, state


def assert_same(sensed, expected):
    ranges, kinds, heading, state = expected
    finite = np.isfinite(ranges)
    assert (np.isfinite(sensed.ranges) == finite).all()
    np.testing.assert_allclose(sensed.ranges[finite], ranges[finite], atol=TOL, rtol=0)
    np.testing.assert_array_equal(sensed.kinds, kinds)
    robot = kinds == KIND_ROBOT
    np.testing.assert_allclose(sensed.neighbour_heading[robot], heading[robot], atol=1e-9)
    np.testing.assert_array_equal(sensed.neighbour_state, state)
    assert np.isnan(sensed.neighbour_heading[~robot]).all()


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("scale", [1.0, 2.6165])
def test_argos_model_matches_brute_force(seed, scale):
    config = load_world_config(arena="arena1")
    rng = np.random.default_rng(seed)
    side, radius = config.arena.side, config.robot.radius * scale
    n = 16 if scale > 1 else 24
    xy, theta, led = random_configuration(rng, n, side, radius)
    reach = config.sensor.range_max * scale
    hw = config.sensor.half_width if seed % 2 == 0 else math.radians(30.0)
    model = SensorModel(1, n, side, radius, reach, hw, model="argos")
    sensed = model.sense(xy, theta, led.astype(np.uint8))
    assert_same(sensed, reference(xy, theta, led, side, radius, reach, hw))
    assert (sensed.kinds == KIND_ROBOT).any() and (sensed.kinds == KIND_WALL).any()
    assert (sensed.kinds == KIND_NONE).any()


def test_a_robot_beside_the_ray_is_seen_but_not_ranged():
    # The sector model ranges a robot anywhere in the wedge; one ray does not.
    config = load_world_config(arena="arena1")
    r = config.robot.radius
    centre = np.array([0.6, 0.6])
    beside = centre + 0.15 * np.array([math.cos(0.3), math.sin(0.3)])  # 17 deg off axis 0
    xy = np.array([centre, beside])
    args = (1, 2, config.arena.side, r, config.sensor.range_max, config.sensor.half_width)
    theta, led = np.zeros(2), np.array([2, 3], dtype=np.uint8)
    sector = SensorModel(*args).sense(xy, theta, led)
    argos = SensorModel(*args, model="argos").sense(xy, theta, led)
    assert sector.kinds[0, 0] == KIND_ROBOT and np.isfinite(sector.ranges[0, 0])
    assert argos.kinds[0, 0] == KIND_NONE and np.isinf(argos.ranges[0, 0])
    # straight ahead, it is ranged by the ray and seen by the camera, LED state and all
    xy[1] = centre + np.array([2 * r + 0.02, 0.0])
    argos = SensorModel(*args, model="argos").sense(xy, theta, led)
    assert argos.kinds[0, 0] == KIND_ROBOT and argos.ranges[0, 0] == pytest.approx(0.02)
    assert argos.neighbour_state[0, 0] == 3


def test_body_scale_reports_readings_in_krembot_units():
    # a scaled world is the unscaled one blown up: the same readings, to rounding
    base = load_world_config(arena="arena1")
    side, r, reach, hw = base.arena.side, base.robot.radius, base.sensor.range_max, 0.39
    rng = np.random.default_rng(3)
    xy, theta, led = random_configuration(rng, 12, side, r)
    led = led.astype(np.uint8)
    for model in ("sector", "argos"):
        one = SensorModel(1, 12, side, r, reach, hw, model=model).sense(xy, theta, led)
        two = SensorModel(1, 12, 2 * side, 2 * r, 2 * reach, hw, model=model, report_scale=2.0)
        two = two.sense(2 * xy, theta, led)
        np.testing.assert_allclose(one.ranges, two.ranges, atol=1e-12)
        np.testing.assert_array_equal(one.kinds, two.kinds)


def test_a_scaled_world_has_a_bigger_body_and_reports_scaled_down_ranges():
    config = with_overrides(load_world_config(arena="arena1"), {"body_scale": 2.6165})
    radius = config.body_radius
    assert radius == pytest.approx(0.085036, abs=1e-6)
    world = WorldBatch(config, 2, 1)
    gap = 0.1  # physical, between the bodies
    poses = [[0.4, 0.6, 0.0], [0.4 + 2 * radius + gap, 0.6, math.pi]]
    world.reset(seeds=[0], options={"poses": poses})
    observation, _ = world.step(Command(np.zeros(2), np.zeros(2), np.ones(2, dtype=np.uint8)))
    assert observation.ranges[0, 0] == pytest.approx(gap / 2.6165)
    assert observation.kinds[0, 0] == KIND_ROBOT
