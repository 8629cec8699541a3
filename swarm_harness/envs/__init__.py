"""Environments for outside learners, in the Farama APIs (PettingZoo, Gymnasium).

- `ForagingParallelEnv` (`pettingzoo.ParallelEnv`): one world, every robot
  drives its own motors every tick.
- `ForagingVectorEnv` (`gymnasium.vector.VectorEnv`): many worlds batched
  (`sim_world.WorldBatch`), one swarm per sub-environment, fixed horizons.
- `ForagingStageEnv` (`pettingzoo.ParallelEnv`): the paper's decision
  problem; the robots forage by themselves and the outside learner chooses
  the avoidance action when a collision stage begins (a semi-MDP step).

Observations, actions, rewards and seeding: `swarm_harness.envs.tick` and
`swarm_harness.envs.stage`.
"""

from swarm_harness.envs.stage import ForagingStageEnv
from swarm_harness.envs.tick import (
    OBS_SIZE,
    ForagingParallelEnv,
    ForagingVectorEnv,
    encode_observation,
)

__all__ = [
    "OBS_SIZE",
    "ForagingParallelEnv",
    "ForagingStageEnv",
    "ForagingVectorEnv",
    "encode_observation",
]
