"""Environments for outside learners, in the Farama APIs (PettingZoo, Gymnasium).

- `ForagingParallelEnv` (`pettingzoo.ParallelEnv`): one world, every robot
  drives its own motors every tick.
- `ForagingVectorEnv` (`gymnasium.vector.VectorEnv`): many worlds batched
  (`sim_world.WorldBatch`), one swarm per sub-environment, fixed horizons.

Observations, actions, rewards and seeding: `swarm_rl.envs.tick`.
"""

from swarm_rl.envs.tick import OBS_SIZE, ForagingParallelEnv, ForagingVectorEnv, encode_observation

__all__ = ["OBS_SIZE", "ForagingParallelEnv", "ForagingVectorEnv", "encode_observation"]
