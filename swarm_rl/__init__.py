"""The robot: foraging behaviour, modular learners and their council, baselines (no rclpy here).

Public API (docs/architecture.md, "Robot core API"):

- `RobotBatch(config, geometry, seeds, robot_ids, *, dt, learning=True)`: B robots
  as arrays; `act(observation) -> Command`; `decisions` after `act`;
  `counters()`, `reset_counters()`; `learning`; `save(path)`, `load(path)`;
  `RobotBatch.for_worlds(config, geometry, seeds, robots, *, dt)` for world-major rows;
  `dt` is the world's tick (``world.dt``), as the geometry is the world's arena.
- `ArenaGeometry(side, base_centres, base_radii)`, `ArenaGeometry.from_arena`.
- `RobotConfig`, `load_robot_config` (config/robot.yaml).
- `Decisions`, `DecisionRecord`, `StageCounters`: what the core reports.
- `LearnerStateError`: an unusable learner state file.
- `METHODS`: the registered methods' names (`swarm_rl.registry`, docs/methods.md).
"""

from typing import Any

from swarm_rl import registry
from swarm_rl.config import RobotConfig, load_robot_config
from swarm_rl.persistence import LearnerStateError
from swarm_rl.records import DecisionRecord, Decisions, StageCounters
from swarm_rl.robot import ArenaGeometry, RobotBatch

__all__ = [
    "METHODS",
    "ArenaGeometry",
    "DecisionRecord",
    "Decisions",
    "LearnerStateError",
    "RobotBatch",
    "RobotConfig",
    "StageCounters",
    "load_robot_config",
    "registry",
]


def __getattr__(name: str) -> Any:
    if name == "METHODS":
        return registry.names()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
