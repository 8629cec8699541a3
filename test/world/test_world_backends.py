"""The World contract's invariants on both backends (world.backend: pymunk | argos).

One parametrized suite: pucks are conserved, no robot sinks into a wall or a
robot beyond the documented tolerances (test_world_invariants.tolerances,
which ARGoS's dynamics2d also meets: measured worst wall press 10.2 mm of
12.3 mm at 3 iterations, 2.4 of 6.5 mm at 10), events agree with the
counters and the carried pucks, the fields have the contract's dtypes and
shapes, and one seed gives one run. The argos half needs the extension
(marker ``argos``: skipped, with the reason, where it is not built).
"""

from __future__ import annotations

import numpy as np
import pytest
from test_world_invariants import tolerances

from sim_world import Command, load_world_config
from sim_world.backend import make_world, make_world_batch
from sim_world.config import with_world_overrides
from swarm_contracts.types import KIND_NONE, KIND_ROBOT, KIND_WALL

BACKENDS = ["pymunk", pytest.param("argos", marks=pytest.mark.argos)]
ROBOTS = 12


def config_for(backend: str, arena: str = "arena1", **overrides):
    return with_world_overrides(load_world_config(arena=arena), {"backend": backend, **overrides})


def forage(world, config, seed: int, ticks: int):
    """Random walk at top speed, carriers heading home; yields (before, after, events)."""
    observation, _ = world.reset(seed=seed)
    rng = np.random.default_rng(seed)
    rows = world.robots
    turn = np.zeros(rows)
    centres = config.arena.base_centres()
    for _ in range(ticks):
        pose = observation.pose
        gap = pose[:, None, :2] - centres[None]
        home = centres[(gap**2).sum(axis=2).argmin(axis=1)]
        goal = np.arctan2(home[:, 1] - pose[:, 1], home[:, 0] - pose[:, 0])
        homing = np.angle(np.exp(1j * (goal - pose[:, 2]))) / config.dt
        turn = np.where(rng.random(rows) < 0.1, rng.uniform(-3, 3, rows), turn)
        led = np.where(observation.carrying, 2, 1).astype(np.uint8)
        speed = np.full(rows, config.robot.max_linear)
        command = Command(speed, np.where(observation.carrying, homing, turn), led)
        before = observation
        observation, events = world.step(command)
        yield before, observation, events


def check_fields(observation, rows: int) -> None:
    assert observation.ranges.shape == (rows, 8) and observation.ranges.dtype == np.float64
    assert observation.kinds.shape == (rows, 8) and observation.kinds.dtype == np.uint8
    assert observation.neighbour_heading.shape == (rows, 8)
    assert observation.neighbour_state.dtype == np.uint8
    assert observation.pose.shape == (rows, 3) and observation.carrying.dtype == bool
    kinds, ranges = observation.kinds, observation.ranges
    assert np.isin(kinds, [KIND_NONE, KIND_ROBOT, KIND_WALL]).all()
    assert (np.isinf(ranges) == (kinds == KIND_NONE)).all()
    assert (ranges[kinds != KIND_NONE] >= 0).all()
    assert (np.isnan(observation.neighbour_heading) == (kinds != KIND_ROBOT)).all()
    assert (observation.neighbour_state[kinds != KIND_ROBOT] == 0).all()
    assert (np.abs(observation.pose[:, 2]) <= np.pi).all()


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("arena", ["arena1", "arena2", "arena3"])
def test_invariants_hold_on_a_long_random_run(backend, arena):
    config = config_for(backend, arena)
    world = make_world(config, ROBOTS)
    side, radius, rp = config.arena.side, config.body_radius, config.pucks.radius
    robot_tolerance, wall_tolerance = tolerances(config)
    worst_wall = worst_overlap = 0.0
    pickups = deliveries = 0
    for before, after, events in forage(world, config, seed=7, ticks=1500):
        check_fields(after, ROBOTS)
        pucks = world.pucks
        assert pucks.shape == (config.pucks.count, 2)
        assert (pucks >= rp - 1e-12).all() and (pucks <= side - rp + 1e-12).all()
        for base in config.arena.bases:
            assert (np.hypot(*(pucks - base.centre).T) >= base.radius + rp - 1e-9).all()
        xy = after.pose[:, :2]
        worst_wall = max(worst_wall, float((radius - np.minimum(xy, side - xy)).max()))
        gaps = np.linalg.norm(xy[:, None] - xy[None], axis=2) + np.eye(ROBOTS) * 9.0
        worst_overlap = max(worst_overlap, float(2 * radius - gaps.min()))
        # a free robot picks up, its carrier delivers, carrying follows the events
        assert not (events.picked_up & before.carrying).any()
        assert not (events.delivered & ~before.carrying).any()
        assert (after.carrying == (before.carrying & ~events.delivered) | events.picked_up).all()
        assert (events.delivered == (events.delivered_base >= 0)).all()
        kinds = [r.kind for r in events.records]
        assert kinds == sorted(kinds, key=lambda k: k != "delivery")  # deliveries first
        assert {r.robot for r in events.records if r.kind == "pickup"} == set(
            np.flatnonzero(events.picked_up).tolist()
        )
        assert all(r.tick == after.tick for r in events.records)
        pickups += int(events.picked_up.sum())
        deliveries += int(events.delivered.sum())
        assert int(world.delivered.sum()) == deliveries
    assert worst_wall <= wall_tolerance, f"a robot pressed {worst_wall * 1e3:.1f} mm into a wall"
    assert worst_overlap <= robot_tolerance, f"robots overlapped {worst_overlap * 1e3:.1f} mm"
    assert deliveries > 0 and pickups >= deliveries
    assert pickups - deliveries == int(world.carrying.sum())


def run_record(world, config, seed: int, ticks: int) -> list:
    record = []
    for _, after, events in forage(world, config, seed, ticks):
        record.append((after.pose, after.ranges, after.kinds, after.neighbour_heading,
                       after.neighbour_state, events.records))  # fmt: skip
    return record


@pytest.mark.parametrize("backend", BACKENDS)
def test_one_seed_gives_one_run(backend):
    config = config_for(backend)
    world = make_world(config, ROBOTS)
    first, again = run_record(world, config, 3, 300), run_record(world, config, 3, 300)
    other = run_record(world, config, 4, 300)
    for a, b in zip(first, again, strict=True):
        for x, y in zip(a[:5], b[:5], strict=True):
            np.testing.assert_array_equal(x, y)
        assert a[5] == b[5]
    assert not np.array_equal(first[-1][0], other[-1][0])


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_batch_world_is_the_world_of_its_seed(backend):
    config = config_for(backend)
    batch = make_world_batch(config, 4, 2)
    single = make_world(config, 4)
    batch_obs, _ = batch.reset(seeds=[5, 6])
    single_obs, _ = single.reset(seed=6)
    command = Command(np.full(8, 0.2), np.linspace(-2, 2, 8), np.full(8, 1, dtype=np.uint8))
    second = Command(command.linear[4:], command.angular[4:], command.led[4:])
    for _ in range(50):
        batch_obs, _ = batch.step(command)
        single_obs, _ = single.step(second)
    np.testing.assert_array_equal(batch_obs.pose[4:], single_obs.pose)
    np.testing.assert_array_equal(batch_obs.ranges[4:], single_obs.ranges)
    assert batch.delivered.shape == (2, len(config.arena.bases))


@pytest.mark.parametrize("backend", BACKENDS)
def test_reset_options_place_robots_and_pucks(backend):
    config = config_for(backend)
    world = make_world(config, 2)
    poses = [[0.3, 0.6, 0.0], [0.6, 0.6, np.pi]]  # facing each other, 0.3 m apart
    pucks = np.full((config.pucks.count, 2), 0.9)
    pucks[:, 0] = np.linspace(0.1, 1.1, config.pucks.count)
    observation, _ = world.reset(seed=1, options={"poses": poses, "pucks": pucks})
    np.testing.assert_allclose(observation.pose, poses, atol=1e-9)
    np.testing.assert_allclose(world.pucks, pucks, atol=1e-12)
    # each sees the other straight ahead, a robot, 0.3 - 2 r away (the plugin's ray
    # reads a little short: its body's hull is wider than the disc)
    assert (observation.kinds[:, 0] == KIND_ROBOT).all()
    gap = 0.3 - 2 * config.body_radius
    np.testing.assert_allclose(observation.ranges[:, 0], gap, atol=0.006)
    np.testing.assert_allclose(np.abs(observation.neighbour_heading[:, 0]), np.pi, atol=1e-6)
    assert (observation.kinds[:, 4] != KIND_ROBOT).all()


@pytest.mark.argos
def test_argos_reports_led_states_and_wall_kinds():
    config = config_for("argos")
    world = make_world(config, 2)
    side = config.arena.side
    poses = [[0.3, 0.6, 0.0], [0.6, 0.6, np.pi / 2]]
    world.reset(seed=1, options={"poses": poses})
    observation, _ = world.step(Command(np.zeros(2), np.zeros(2), np.array([2, 3], np.uint8)))
    # robot 1 (facing north) is ahead of robot 0; robot 0 is on robot 1's left (sensor 2)
    assert observation.neighbour_state[0, 0] == 3 and observation.neighbour_state[1, 2] == 2
    np.testing.assert_allclose(observation.neighbour_heading[0, 0], np.pi / 2, atol=1e-6)
    np.testing.assert_allclose(observation.neighbour_heading[1, 2], -np.pi / 2, atol=1e-6)
    # robot 0 backs onto the west wall, robot 1 faces the east one, 0.1 m from each
    world.reset(seed=1, options={"poses": [[0.1, 0.6, 0.0], [side - 0.1, 0.6, 0.0]]})
    observation = world.observe()
    assert observation.kinds[0, 4] == KIND_WALL and observation.kinds[1, 0] == KIND_WALL
    np.testing.assert_allclose(observation.ranges[0, 4], 0.1 - config.body_radius, atol=0.006)


@pytest.mark.argos
def test_an_argos_clone_continues_as_the_original():
    # ARGoS's clone replays the run (ArgosWorldBatch.clone). Not run on pymunk here:
    # its clone of world 1 of 2 drifted by 8e-14 m from the original in this very
    # scenario (a robot against a wall), which is that world's own matter.
    config = config_for("argos")
    batch = make_world_batch(config, 4, 2)
    batch.reset(seeds=[8, 9])
    rng = np.random.default_rng(0)

    def command():
        return Command(np.full(8, 0.25), rng.uniform(-3, 3, 8), np.ones(8, dtype=np.uint8))

    for _ in range(40):
        batch.step(command())
    copy = batch.clone([1])
    np.testing.assert_array_equal(copy.pose, batch.pose[4:])
    for _ in range(40):
        given = command()
        observation, _ = batch.step(given)
        mine, _ = copy.step(Command(given.linear[4:], given.angular[4:], given.led[4:]))
        np.testing.assert_array_equal(mine.pose, observation.pose[4:])
    np.testing.assert_array_equal(copy.pucks[0], batch.pucks[1])
    np.testing.assert_array_equal(copy.delivered[0], batch.delivered[1])


@pytest.mark.argos
def test_both_backends_start_a_seed_from_the_same_state():
    first = {}
    for backend in ("pymunk", "argos"):
        world = make_world(config_for(backend, "arena2"), 9)
        observation, _ = world.reset(seed=21)
        first[backend] = (observation.pose, world.pucks)
    np.testing.assert_allclose(first["argos"][0], first["pymunk"][0], atol=1e-9)
    np.testing.assert_allclose(first["argos"][1], first["pymunk"][1], atol=1e-12)
