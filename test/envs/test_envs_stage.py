"""swarm_harness.envs.stage: the paper's decision problem as a PettingZoo environment."""

from __future__ import annotations

import threading

import pytest
from pettingzoo.test import parallel_api_test

from swarm_harness.envs import ForagingStageEnv
from swarm_harness.envs.example import main as example_main


def test_parallel_api() -> None:
    env = ForagingStageEnv(robots=4, max_cycles=400)
    parallel_api_test(env, num_cycles=300)
    env.close()


def _play(env: ForagingStageEnv, seed: int) -> tuple[list, float]:
    """A fixed policy (heading from the state bits); the trace of what the env returned."""
    observations, infos = env.reset(seed=seed)
    trace, total = [], 0.0
    while env.agents:
        actions = {
            a: int(observations[a][:8].argmin() if observations[a][:8].any() else 0)
            for a in env.agents
            if infos[a]["decide"]
        }
        observations, rewards, _, _, infos = env.step(actions)
        trace.append((sorted(actions.items()), sorted(rewards.items())))
        total += sum(rewards.values())
    return trace, total


def test_one_seed_one_run_and_rewards_are_the_robots_stage_rewards() -> None:
    env = ForagingStageEnv(robots=6, max_cycles=1500)
    first, total = _play(env, 3)
    counters = env.robot_batch.counters()
    # delta: the utility is the stage reward; every completed stage was paid once
    assert total == pytest.approx(float(counters.reward.sum()))
    assert sum(len(actions) for actions, _ in first) == int(counters.stages.sum())
    again, _ = _play(ForagingStageEnv(robots=6, max_cycles=1500), 3)
    assert first == again
    env.close()


def test_only_the_robots_whose_stage_begins_must_act() -> None:
    env = ForagingStageEnv(robots=6, max_cycles=600)
    observations, infos = env.reset(seed=0)
    deciding = [a for a in env.agents if infos[a]["decide"]]
    assert deciding and all(observations[a][8] == 1 for a in deciding)
    assert all(observations[a][8] == 0 for a in env.agents if a not in deciding)
    with pytest.raises(ValueError, match="must act"):
        env.step({})
    with pytest.raises(ValueError, match=r"integer 0\.\.7"):
        env.step({a: 9 for a in deciding})
    env.step({a: 0 for a in env.agents})  # the others' actions are ignored
    env.close()


def test_reset_and_close_leave_no_thread_behind() -> None:
    before = threading.active_count()
    env = ForagingStageEnv(robots=4, max_cycles=2000)
    for seed in range(3):
        env.reset(seed=seed)  # each reset stops the previous episode's worker
    env.close()
    assert threading.active_count() == before


@pytest.mark.slow
def test_the_example_learner_beats_random(capsys: pytest.CaptureFixture[str]) -> None:
    example_main(["--robots", "8", "--minutes", "10", "--train-episodes", "3", "--seeds", "3"])
    lines = {line.split(":")[0].strip(): line for line in capsys.readouterr().out.splitlines()}

    def figures(name: str) -> tuple[float, float]:
        line = lines[name]
        reward = float(line.split("mean stage reward ")[1].split()[0])
        pucks = float(line.split("pucks ")[1].split()[0])
        return reward, pucks

    random_reward, random_pucks = figures("random")
    learned_reward, learned_pucks = figures("learned table")
    assert learned_reward > random_reward + 0.5  # what it learns
    assert learned_pucks > random_pucks  # and what the paper measures
