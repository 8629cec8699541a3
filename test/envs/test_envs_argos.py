"""The PettingZoo environment over the paper's simulator (world.backend: argos)."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from sim_world import load_world_config
from sim_world.config import with_world_overrides
from swarm_harness.envs import ForagingParallelEnv

pytestmark = pytest.mark.argos


def test_the_parallel_env_runs_on_argos() -> None:
    config = with_world_overrides(load_world_config(), {"backend": "argos"})
    env = ForagingParallelEnv(robots=4, max_cycles=200, world_config=config)
    parallel_api_test(env, num_cycles=50)
    observations, _ = env.reset(seed=3)
    assert set(observations) == set(env.possible_agents)
    while env.agents:  # to the horizon (parallel_api_test left it at its 50 cycles)
        actions = {agent: env.action_space(agent).sample() for agent in env.agents}
        observations, rewards, _, _, _ = env.step(actions)
        assert all(np.isfinite(r) for r in rewards.values())
        assert all(np.isfinite(o).all() for o in observations.values())
    assert env.world.tick == env.max_cycles
