"""The world's settings: arena geometry, physics, robot and sensor constants, pucks.

All of them come from one YAML file (``config/world.yaml``), whose two
top-level keys are ``world`` (the constants every arena shares) and
``arenas`` (one geometry per arena name). `load_world_config` picks one arena
and returns a single frozen `WorldConfig`. Degrees appear only in keys ending
in ``_deg``; the properties without that suffix give radians.
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from swarm_contracts.configio import (
    Config,
    ConfigError,
    add_arguments,
    from_mapping,
    load,
    overrides_from_arguments,
    packaged_config,
    with_overrides,
)
from swarm_contracts.types import SENSORS

__all__ = [
    "SECTORS",
    "ArenaConfig",
    "BaseConfig",
    "BodyConfig",
    "PhysicsConfig",
    "PucksConfig",
    "SensorConfig",
    "WorldConfig",
    "WorldFile",
    "WorldSettings",
    "add_world_arguments",
    "default_config_path",
    "load_world_config",
    "with_world_overrides",
    "world_overrides",
]

SECTORS = SENSORS
"""Number of range sensors (sectors) per robot (`swarm_contracts.types.SENSORS`)."""

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]


class BaseConfig(Config):
    """One home base: a disc on the floor where carried pucks are dropped."""

    centre: tuple[float, float]
    """Centre (x, y) in the arena frame, m."""
    radius: Positive
    """Radius, m (the paper's bases are 0.3 m across)."""


class ArenaConfig(Config):
    """A square, walled arena with its origin at the lower-left corner."""

    side: Positive
    """Inner side length, m (1.2247 m gives the paper's 1.5 m^2)."""
    bases: tuple[BaseConfig, ...] = Field(min_length=1)
    """The home bases."""

    def base_centres(self) -> np.ndarray:
        """Bases' centres, shape (K, 2), m."""
        return np.array([b.centre for b in self.bases], dtype=float).reshape(-1, 2)

    def base_radii(self) -> np.ndarray:
        """Bases' radii, shape (K,), m."""
        return np.array([b.radius for b in self.bases], dtype=float)


class PhysicsConfig(Config):
    """Chipmunk (pymunk) integration settings."""

    substeps: Annotated[int, Field(ge=1, le=100)] = 3
    """Physics steps per control tick (each dt / substeps long)."""
    collision_slop: NonNegative = 0.0005
    """Overlap Chipmunk allows without correcting it, m."""
    collision_bias: Annotated[float, Field(gt=0, lt=1)] = 1e-7
    """Fraction of an overlap left uncorrected after one second."""
    iterations: Annotated[int, Field(ge=1, le=1000)] = 10
    """Chipmunk solver iterations per physics step."""
    threads: Annotated[int, Field(ge=1, le=64)] = 1
    """Threads stepping a batch's worlds (each world's space in one thread, so
    runs stay deterministic); 1 when processes already fill the cores."""
    push: bool = True
    """Robots push one another (true, as ARGoS's dynamics2d lets them) or a
    commanded velocity loses its part into the robots it touches (false).
    Walls hold a robot back in both modes (docs/model.md, "World readings")."""
    push_depth: Annotated[float, Field(ge=0, le=0.05)] = 0.002
    """With push: a commanded velocity loses its part into a robot only once the
    two bodies overlap by more than this, m (a jammed crowd resists a push)."""


class BodyConfig(Config):
    """Krembot body and drive limits."""

    radius: Positive = 0.0325
    """Body radius, m (the Krembot is 0.065 m across)."""
    mass: Positive = 0.3
    """Body mass, kg (matters only when robots push each other)."""
    max_linear: Positive = 0.25
    """Top linear speed, m/s; commands are clamped to +-this."""
    max_turn_rate_deg: Annotated[float, Field(gt=0, le=3600)] = 375.0
    """Top turn rate, deg/s; commands are clamped to +-this."""

    @property
    def max_angular(self) -> float:
        """Top turn rate, rad/s."""
        return math.radians(self.max_turn_rate_deg)


class SensorConfig(Config):
    """The 8 range sensors."""

    model: Literal["sector", "argos"] = "argos"
    """``sector``: each sensor reads the nearest robot or wall in its +-half_width
    wedge, exactly. ``argos``: the ARGoS3 Krembot plugin's model, range from one
    ray along the sensor's axis, robots seen by the colour camera's LED blobs
    in the wedge (sim_world/argos_sensing.py)."""

    range_min: NonNegative = 0.07
    """The Krembot's nominal near limit, m from the body surface (see clamp_below_min)."""
    range_max: Positive = 0.255
    """Farthest distance sensed, m from the body surface."""
    half_width_deg: Annotated[float, Field(gt=0, le=90)] = 22.5
    """Half the angular width of each sector, deg."""
    clamp_below_min: bool = False
    """Report objects nearer than range_min as range_min (true) or at their distance."""

    @property
    def half_width(self) -> float:
        """Half the angular width of each sector, rad."""
        return math.radians(self.half_width_deg)


class PucksConfig(Config):
    """Pucks: flat discs robots drive over, pick up and carry to a base."""

    count: Annotated[int, Field(ge=0, le=10000)] = 20
    """Pucks on the floor at any time."""
    radius: Positive = 0.05
    """Puck radius, m (the paper's pucks are 0.1 m across)."""
    pickup_radius: Positive = 0.05
    """A free robot picks a puck up when its centre is this close to the puck's, m."""
    spawn_attempts: Annotated[int, Field(ge=1)] = 10000
    """Random draws tried for a free spot before placing a puck fails with an error."""


BodyScale = Annotated[float, Field(ge=0.25, le=4.0)]
Backend = Literal["pymunk", "argos"]


class WorldSettings(Config):
    """Settings shared by every arena (the ``world`` section of the file)."""

    dt: Annotated[float, Field(gt=0, le=10)] = 0.1
    """The world's tick, s (10 Hz): the one key of the control period; the robots are
    given it (in ROS by the arena's announcement), they hold no copy."""
    backend: Backend = "pymunk"
    """The simulator behind the World contract: ``pymunk`` (sim_world.world) or
    ``argos``, ARGoS3 with the Krembot plugin (sim_world/argos; needs
    tools/argos.sh; physics.substeps is its dynamics2d iterations per tick)."""
    body_scale: BodyScale = 1.0
    """Scales the robot's body (radius robot.radius * body_scale) and its sensors'
    physical reach together; readings are reported divided by it, so they read
    like a Krembot's. 2.6165 is the ARGoS Krembot plugin's foot-bot body."""
    start_clearance: NonNegative = 0.005
    """Minimum gap between robots' bodies, and to walls, at the start, m."""
    physics: PhysicsConfig = PhysicsConfig()
    robot: BodyConfig = BodyConfig()
    sensor: SensorConfig = SensorConfig()
    pucks: PucksConfig = PucksConfig()


class WorldFile(Config):
    """The whole world file: shared settings and the arenas by name."""

    world: WorldSettings = WorldSettings()
    arenas: dict[str, ArenaConfig]


class WorldConfig(WorldSettings):
    """Everything a world needs: the shared settings (`WorldSettings`) and one arena."""

    name: str
    """The arena's name, e.g. ``arena1``."""
    arena: ArenaConfig

    @property
    def body_radius(self) -> float:
        """The robot body's physical radius, robot.radius * body_scale, m."""
        return self.robot.radius * self.body_scale


def default_config_path() -> Path:
    """The packaged ``world.yaml``: this checkout's ``config/``, else the installed share/."""
    return packaged_config("world.yaml")


def check_geometry(config: WorldConfig, source: str) -> None:
    """ConfigError for geometry that validates field by field but is impossible together
    (a base outside the arena, a robot or puck wider than it), naming `source`."""
    side = config.arena.side
    where = f"{source}: arenas.{config.name}"
    for i, base in enumerate(config.arena.bases):
        x, y = base.centre
        if not (0 <= x <= side and 0 <= y <= side):
            raise ConfigError(f"{where}.bases.{i}.centre: {base.centre} is outside the arena")
    if 2 * config.body_radius >= side:
        raise ConfigError(f"{source}: world.robot.radius: robot does not fit the arena")
    if 2 * config.pucks.radius >= side:
        raise ConfigError(f"{source}: world.pucks.radius: puck does not fit the arena")


def load_world_config(
    path: str | os.PathLike[str] | None = None, arena: str = "arena1"
) -> WorldConfig:
    """Load the world file at `path` (default: `default_config_path`) for arena `arena`.

    Raises `ConfigError` naming the file and the key for an unknown key, a
    wrong type, a value out of range, an unknown arena or an impossible geometry.
    """
    path = Path(path) if path is not None else default_config_path()
    whole = load(WorldFile, path)
    if arena not in whole.arenas:
        known = ", ".join(sorted(whole.arenas)) or "none"
        raise ConfigError(f"{path}: arenas.{arena}: no such arena (the file has: {known})")
    data = whole.world.model_dump()
    data.update(name=arena, arena=whole.arenas[arena].model_dump())
    config = from_mapping(WorldConfig, data, str(path))
    check_geometry(config, str(path))
    return config


WORLD_FLAGS_SKIP = ("name", "arena.")
"""World settings without a flag: the arena is chosen by name, its geometry is the file's."""


def add_world_arguments(parser: argparse.ArgumentParser) -> None:
    """A ``--world.KEY`` flag per world setting, generated from the configuration tree."""
    add_arguments(parser, load_world_config(), "world.", skip=WORLD_FLAGS_SKIP)


def world_overrides(namespace: argparse.Namespace) -> dict[str, object]:
    """The world settings given as ``--world.KEY`` flags (dotted keys, without the prefix)."""
    return overrides_from_arguments(namespace, "world.")


def with_world_overrides(
    config: WorldConfig, overrides: dict[str, object], source: str = "command line"
) -> WorldConfig:
    """`config` with `overrides`, validated like the file (geometry included)."""
    if not overrides:
        return config
    config = with_overrides(config, overrides, source, "world.")
    check_geometry(config, source)
    return config
