"""The world's YAML: arena geometry, strict loading, and errors for bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from sim_world import (
    Command,
    ConfigError,
    PlacementError,
    World,
    WorldBatch,
    default_config_path,
    load_world_config,
)
from swarm_contracts.configio import with_overrides


@pytest.fixture
def packaged():
    return yaml.safe_load(default_config_path().read_text())


def write(tmp_path, data):
    path = tmp_path / "world.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_three_square_arenas_of_one_and_a_half_square_metres():
    for name in ("arena1", "arena2", "arena3"):
        arena = load_world_config(arena=name).arena
        assert arena.side**2 == pytest.approx(1.5, abs=1e-6)
        assert (arena.base_radii() == 0.15).all()  # 0.3 m across
    side = load_world_config().arena.side
    one = load_world_config(arena="arena1").arena
    np.testing.assert_allclose(one.base_centres(), [[side / 2, side / 2]], atol=1e-7)
    two = load_world_config(arena="arena2").arena
    (x, y), r = two.bases[0].centre, two.bases[0].radius
    assert len(two.bases) == 1 and x == pytest.approx(r) and y == pytest.approx(r)  # corner
    three = load_world_config(arena="arena3").arena
    (a, b) = three.base_centres()
    assert len(three.bases) == 2
    np.testing.assert_allclose(a + b, [side, side], atol=1e-7)  # opposite corners
    assert a[0] == a[1] and 0.15 < a[0] < side / 4  # near, not touching, a corner
    assert np.hypot(*(a - b)) > 4 * 0.15


def test_constants_from_the_spec():
    config = load_world_config()
    assert config.dt == 0.1
    assert config.robot.radius == 0.0325 and config.robot.max_linear == 0.25
    assert config.sensor.range_min == 0.07 and config.sensor.range_max == 0.255
    assert config.sensor.half_width == pytest.approx(math.pi / 8)
    assert config.pucks.radius == 0.05
    assert config.physics.collision_slop == 0.0005
    # a Krembot turns 180 degrees in 0.48 s (krembot_sim's calibration, docs/model.md)
    assert config.robot.max_angular == pytest.approx(math.radians(375))


def test_config_is_frozen():
    config = load_world_config()
    with pytest.raises(Exception, match="frozen"):
        config.dt = 0.2


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        (lambda d: d["world"]["robot"].update(radiuss=0.03), "world.robot.radiuss"),
        (lambda d: d["world"]["sensor"].update(range_max="0.3"), "world.sensor.range_max"),
        (lambda d: d["world"]["pucks"].update(count=2.5), "world.pucks.count"),
        (lambda d: d["world"]["pucks"].update(count=True), "world.pucks.count"),
        (lambda d: d["world"].update(dt=-0.1), "world.dt"),
        (lambda d: d["world"]["physics"].update(substeps=0), "world.physics.substeps"),
        (lambda d: d["arenas"]["arena1"].update(bases=[]), "arenas.arena1.bases"),
        (lambda d: d["arenas"]["arena2"]["bases"][0].update(radius=0), "arenas.arena2.bases.0"),
        (lambda d: d.update(extra=1), "extra"),
    ],
)
def test_bad_values_name_the_file_and_the_key(tmp_path, packaged, edit, key):
    edit(packaged)
    path = write(tmp_path, packaged)
    arena = "arena2" if "arena2" in key else "arena1"
    with pytest.raises(ConfigError) as error:
        load_world_config(path, arena)
    assert str(path) in str(error.value) and key in str(error.value)


def test_unknown_arena_and_impossible_geometry(tmp_path, packaged):
    with pytest.raises(ConfigError, match=r"arenas\.arena9: no such arena.*arena1, arena2"):
        load_world_config(arena="arena9")
    packaged["arenas"]["arena3"]["bases"][1]["centre"] = [2.0, 0.5]
    path = write(tmp_path, packaged)
    with pytest.raises(ConfigError, match=r"arenas\.arena3\.bases\.1\.centre.*outside"):
        load_world_config(path, "arena3")
    with pytest.raises(ConfigError, match="cannot read"):
        load_world_config(tmp_path / "missing.yaml")
    (tmp_path / "bad.yaml").write_text("world: [unclosed")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_world_config(tmp_path / "bad.yaml")


def test_too_many_robots_is_a_clear_error_not_a_hang():
    config = load_world_config()
    with pytest.raises(PlacementError, match="cannot fit"):
        World(config, 2000).reset(seed=0)
    # Under the packing bound but beyond what even the lattice fallback holds.
    with pytest.raises(PlacementError, match="hexagonal lattice"):
        World(config, 330).reset(seed=0)
    World(config, 100).reset(seed=0)  # the benchmark's largest swarm fits


def test_a_scaled_body_swarm_too_dense_for_random_placement_starts_on_a_lattice():
    config = with_overrides(load_world_config(), {"body_scale": 2.6165})
    world = World(config, 36)  # about 55 % of the floor
    world.reset(seed=0)
    xy = world.pose[:, :2]
    gaps = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1)) + np.eye(36)
    assert gaps.min() >= 2 * config.body_radius + config.start_clearance - 1e-12
    low = config.body_radius + config.start_clearance
    assert (xy >= low - 1e-12).all() and (xy <= config.arena.side - low + 1e-12).all()
    with pytest.raises(PlacementError, match="hexagonal lattice"):
        World(config, 43).reset(seed=0)


def test_new_world_readings_are_validated():
    for key, value in (
        ("sensor.model", "rays"),
        ("body_scale", 0.0),
        ("body_scale", 10.0),
        ("physics.push", "yes"),
    ):
        with pytest.raises(ConfigError, match=key.split(".")[-1]):
            with_overrides(load_world_config(), {key: value})
    config = load_world_config()
    assert (config.sensor.model, config.physics.push, config.body_scale) == ("argos", True, 1.0)


def test_bad_arguments():
    config = load_world_config()
    for robots in (0, -3, 2.5, True):
        with pytest.raises(ValueError, match="robots"):
            World(config, robots)
    with pytest.raises(ValueError, match="worlds"):
        WorldBatch(config, 4, 0)
    world = World(config, 4)
    with pytest.raises(RuntimeError, match="reset"):
        world.step(Command.zeros(4))
    with pytest.raises(TypeError):
        world.reset(seed=1.5)
    with pytest.raises(ValueError, match="non-negative"):
        world.reset(seed=-1)
    with pytest.raises(ValueError, match="2 seeds"):
        WorldBatch(config, 4, 2).reset(seeds=[1])
    world.reset(seed=0)
    with pytest.raises(ValueError, match=r"Command.linear must have shape \(4,\)"):
        world.step(Command(np.zeros(3), np.zeros(4), np.zeros(4, np.uint8)))
    with pytest.raises(ValueError, match=r"Command\.angular has non-finite"):
        world.step(Command(np.zeros(4), np.full(4, np.nan), np.zeros(4, np.uint8)))
    with pytest.raises(ValueError, match=r"Command\.led must be integers 0\.\.3"):
        world.step(Command(np.zeros(4), np.zeros(4), np.full(4, 7, np.uint8)))
    with pytest.raises(ValueError, match="unknown reset options"):
        world.reset(seed=0, options={"posess": None})
    with pytest.raises(ValueError, match="stick out"):
        world.reset(seed=0, options={"poses": np.zeros((4, 3))})


def test_commands_are_clamped_to_the_robot_limits():
    config = load_world_config()
    world = World(config, 1)
    start = [[0.3, 0.3, 0.0]]
    world.reset(seed=0, options={"poses": start})
    observation, _ = world.step(Command(np.array([5.0]), np.array([100.0]), np.zeros(1, np.uint8)))
    moved = np.hypot(*(observation.pose[0, :2] - start[0][:2]))
    assert moved == pytest.approx(config.robot.max_linear * config.dt, rel=1e-9)
    assert observation.pose[0, 2] == pytest.approx(config.robot.max_angular * config.dt)


def test_the_compiled_command_check_clamps_as_the_general_one():
    # float64/uint8 commands take one compiled pass (kernels.clamp_commands); any
    # other types take the numpy path: both must give the same values, bit for bit
    config = load_world_config()
    world = World(config, 64)
    world.reset(seed=0)
    batch = world._batch
    rng = np.random.default_rng(3)
    linear = np.concatenate([rng.uniform(-2, 2, 60), [0.0, -0.0, 1e308, -1e308]])
    angular = np.concatenate([rng.uniform(-50, 50, 60), [-0.0, 0.0, -1e308, 1e308]])
    led = rng.integers(0, 4, 64).astype(np.uint8)
    fast = batch._check(Command(linear, angular, led))
    general = batch._check_any(Command(linear.copy(), angular.copy(), led.copy()))
    for a, b in zip(fast, general, strict=True):
        assert a.dtype == b.dtype and np.array_equal(a.view(np.uint8), b.view(np.uint8))
    assert fast[0].max() == config.robot.max_linear  # clamped, both ways
    assert fast[1].min() == -config.robot.max_angular
    as_ints = batch._check(Command(np.zeros(64, np.float32), np.zeros(64), led.astype(np.int64)))
    assert as_ints[2].dtype == np.uint8 and np.array_equal(as_ints[2], led)


def test_a_world_config_is_the_shared_settings_and_one_arena():
    # issue 26: WorldConfig extends WorldSettings, whose fields are declared once
    from sim_world.config import WorldConfig, WorldFile, WorldSettings, default_config_path
    from swarm_contracts.configio import load

    assert issubclass(WorldConfig, WorldSettings)
    assert set(WorldConfig.model_fields) == set(WorldSettings.model_fields) | {"name", "arena"}
    config = load_world_config(None, "arena2")
    shared = {key: getattr(config, key) for key in WorldSettings.model_fields}
    assert WorldSettings(**shared) == load(WorldFile, default_config_path()).world
