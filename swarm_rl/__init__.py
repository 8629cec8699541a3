"""The robot: foraging behaviour, modular learners and their council, baselines (no rclpy here).

Public API (docs/architecture.md, "Robot core API"):

- `RobotBatch(config, geometry, seeds, robot_ids, *, learning=True)`: B robots
  as arrays; `act(observation) -> Command`; `decisions` after `act`;
  `counters()`, `reset_counters()`; `learning`; `save(path)`, `load(path)`;
  `RobotBatch.for_worlds(config, geometry, seeds, robots)` for world-major rows.
- `ArenaGeometry(side, base_centres, base_radii)`, `ArenaGeometry.from_arena`.
- `RobotConfig`, `load_robot_config` (config/robot.yaml).
- `Decisions`, `DecisionRecord`, `StageCounters`: what the core reports.
- `LearnerStateError`: an unusable learner state file.
"""

from swarm_rl.config import METHODS, RobotConfig, load_robot_config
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
]
