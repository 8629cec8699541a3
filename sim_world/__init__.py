"""The foraging world: arenas, pymunk physics, Krembot sensors, pucks (no rclpy here).

Public API (docs/architecture.md, "World core API"): `World`, `WorldBatch`,
`Observation`, `Command`, `Events`, `Event`, and the configuration
(`load_world_config`, `WorldConfig` and its groups).
"""

from sim_world.config import (
    SECTORS,
    ArenaConfig,
    BaseConfig,
    PhysicsConfig,
    PucksConfig,
    RobotConfig,
    SensorConfig,
    WorldConfig,
    default_config_path,
    load_world_config,
)
from sim_world.configio import ConfigError
from sim_world.placement import PlacementError
from sim_world.types import (
    KIND_NONE,
    KIND_ROBOT,
    KIND_WALL,
    LED_AVOIDING,
    LED_CARRYING,
    LED_OFF,
    LED_SEARCHING,
    Command,
    Event,
    Events,
    Observation,
)
from sim_world.world import World, WorldBatch

__all__ = [
    "KIND_NONE",
    "KIND_ROBOT",
    "KIND_WALL",
    "LED_AVOIDING",
    "LED_CARRYING",
    "LED_OFF",
    "LED_SEARCHING",
    "SECTORS",
    "ArenaConfig",
    "BaseConfig",
    "Command",
    "ConfigError",
    "Event",
    "Events",
    "Observation",
    "PhysicsConfig",
    "PlacementError",
    "PucksConfig",
    "RobotConfig",
    "SensorConfig",
    "World",
    "WorldBatch",
    "WorldConfig",
    "default_config_path",
    "load_world_config",
]
