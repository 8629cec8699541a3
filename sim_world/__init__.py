"""The foraging world: arenas, pymunk physics, Krembot sensors, pucks (no rclpy here).

Public API (docs/architecture.md, "World core API"): `World`, `WorldBatch`,
`Observation`, `Command`, `Events`, `Event`, and the configuration
(`load_world_config`, `WorldConfig` and its groups).
"""

import importlib

from sim_world.config import (
    SECTORS,
    ArenaConfig,
    BaseConfig,
    BodyConfig,
    PhysicsConfig,
    PucksConfig,
    SensorConfig,
    WorldConfig,
    default_config_path,
    load_world_config,
)
from swarm_contracts.configio import ConfigError
from swarm_contracts.types import (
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

# The world and placement modules load the compiled kernels (numba and LLVM,
# about 50 MB): they are imported on first use, so that a robot's controller,
# which imports sim_world only for its types and settings, never loads them.
_LAZY = {"World": "world", "WorldBatch": "world", "PlacementError": "placement"}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        value = getattr(importlib.import_module(f"sim_world.{_LAZY[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'sim_world' has no attribute {name!r}")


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
    "BodyConfig",
    "Command",
    "ConfigError",
    "Event",
    "Events",
    "Observation",
    "PhysicsConfig",
    "PlacementError",
    "PucksConfig",
    "SensorConfig",
    "World",
    "WorldBatch",
    "WorldConfig",
    "default_config_path",
    "load_world_config",
]
