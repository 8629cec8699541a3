"""swarm_harness.envs: the PettingZoo and Gymnasium environments over the world."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from swarm_harness.envs import OBS_SIZE, ForagingParallelEnv, ForagingVectorEnv


def homing(obs: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A hand-written forager: home along the observed base bearing, else wander."""
    if obs[24] > 0.5:
        turn = np.arctan2(obs[26], obs[25])
        return np.array([0.2 if abs(turn) < 0.5 else 0.0, 4.0 * turn])
    blocked = min(obs[7], obs[0], obs[1]) < 0.3  # something ahead within 7.6 cm
    return np.array([0.0 if blocked else 0.2, 3.0 if blocked else rng.uniform(-1.0, 1.0)])


def test_parallel_api() -> None:
    parallel_api_test(ForagingParallelEnv(robots=3, max_cycles=100), num_cycles=150)


def _episode(policy: str, ticks: int, seed: int = 1) -> tuple[float, int]:
    env = ForagingParallelEnv(robots=4, max_cycles=ticks)
    env.action_space("robot_0").seed(seed)
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(0)
    total = 0.0
    while env.agents:
        if policy == "homing":
            actions = {a: homing(obs[a], rng) for a in env.agents}
        else:
            actions = {a: env.action_space(a).sample() for a in env.agents}
        obs, rewards, _, _, _ = env.step(actions)
        assert all(env.observation_space(a).contains(o) for a, o in obs.items())
        total += sum(rewards.values())
    return total, int(env.world.delivered.sum())


def test_rewards_are_deliveries_and_the_base_bearing_leads_home() -> None:
    homing_reward, homing_delivered = _episode("homing", 1500)
    random_reward, random_delivered = _episode("random", 1500)
    assert homing_reward == homing_delivered and random_reward == random_delivered
    # homing by the observation's base bearing only works if the bearing is right
    assert homing_reward >= 20 and homing_reward > 3 * random_reward + 10


def test_a_world_of_the_vector_env_is_the_world_alone() -> None:
    rng = np.random.default_rng(2)
    vector = ForagingVectorEnv(num_envs=2, robots=3, max_cycles=500)
    alone = ForagingParallelEnv(robots=3, max_cycles=500)
    vobs, info = vector.reset(seed=[4, 9])
    aobs, _ = alone.reset(seed=9)
    assert list(info["seeds"]) == [4, 9] and vobs.shape == (2, 3, OBS_SIZE)
    for _ in range(200):
        actions = rng.uniform(-1, 1, (2, 3, 2)) * np.array([0.25, 6.0])
        vobs, reward, _, _, info = vector.step(actions)
        aobs, arew, _, _, _ = alone.step({f"robot_{i}": actions[1, i] for i in range(3)})
        assert np.array_equal(vobs[1], np.stack([aobs[f"robot_{i}"] for i in range(3)]))
        assert np.array_equal(info["robot_rewards"][1], [arew[f"robot_{i}"] for i in range(3)])
        assert reward[1] == info["robot_rewards"][1].sum()


def test_same_seed_same_episode_and_unseeded_resets_continue() -> None:
    one, two = ForagingParallelEnv(robots=2), ForagingParallelEnv(robots=2)
    first, _ = one.reset(seed=7)
    again, _ = two.reset(seed=7)
    assert all(np.array_equal(first[a], again[a]) for a in first)
    following, _ = one.reset()  # seed 8
    eight, _ = two.reset(seed=8)
    assert all(np.array_equal(following[a], eight[a]) for a in following)


def test_vector_env_truncates_together_then_autoresets() -> None:
    env = ForagingVectorEnv(num_envs=2, robots=2, max_cycles=5)
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape)
    for _ in range(4):
        _, _, terminated, truncated, _ = env.step(zero)
        assert not truncated.any() and not terminated.any()
    _, _, _, truncated, _ = env.step(zero)
    assert truncated.all()
    obs, reward, _, truncated, info = env.step(zero)  # the next-step autoreset
    fresh, _ = ForagingVectorEnv(num_envs=2, robots=2, max_cycles=5).reset(seed=2)
    assert np.array_equal(obs, fresh) and not truncated.any() and list(info["seeds"]) == [2, 3]
    assert not reward.any()


def test_nothing_in_range_reads_one() -> None:
    env = ForagingParallelEnv(robots=1)
    obs, _ = env.reset(seed=0, options={"poses": np.array([[0.61, 0.61, 0.0]])})
    assert np.array_equal(obs["robot_0"][0:8], np.ones(8))  # the world reads inf
    assert np.array_equal(obs["robot_0"][8:24], np.zeros(16))


def test_bad_input_is_refused_clearly() -> None:
    env = ForagingParallelEnv(robots=2)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="no action for"):
        env.step({"robot_0": np.zeros(2)})
    with pytest.raises(ValueError, match="finite"):
        env.step({"robot_0": np.zeros(2), "robot_1": np.array([np.nan, 0.0])})
    vector = ForagingVectorEnv(num_envs=2, robots=2)
    with pytest.raises(RuntimeError, match="reset"):
        vector.step(np.zeros((2, 2, 2)))
    vector.reset(seed=0)
    with pytest.raises(ValueError, match="shaped"):
        vector.step(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="robots"):
        ForagingParallelEnv(robots=0)
