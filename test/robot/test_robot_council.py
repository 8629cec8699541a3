"""The council: Algorithm 1 for both sigma units, and sampling from its distribution."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarm_contracts.configio import with_overrides
from swarm_rl import council
from swarm_rl.config import RobotConfig
from swarm_rl.methods import ModularMethod, StageInput, Transition


def algorithm_1(directions_deg: list[float], sigma: float, step: bool) -> list[float]:
    """Algorithm 1 of the paper, transcribed line by line (step: differences in 45-deg steps)."""
    a = [0, 45, 90, 135, 180, 225, 270, 315]
    p = [0.0] * 8
    for d in directions_deg:
        for i in range(8):
            diff = abs(d - a[i])
            if diff > 180:
                diff = 360 - diff
            if step:
                diff = diff / 45
            p[i] = p[i] + math.exp(-0.5 * (diff / sigma) ** 2)
    total = sum(p)
    return [v / total for v in p]


@pytest.mark.parametrize("unit", ["deg", "step"])
@pytest.mark.parametrize("sigma", [2.0, 0.7, 30.0])
def test_distribution_equals_algorithm_1(unit, sigma):
    rng = np.random.default_rng(5)
    votes = rng.integers(0, 8, (50, 8))
    got = council.distribution(votes, council.kernel(sigma, unit))
    for row, vote in zip(got, votes, strict=True):
        expected = algorithm_1([45.0 * v for v in vote], sigma, unit == "step")
        assert row == pytest.approx(expected, rel=1e-12, abs=1e-300)


def test_literal_sigma_is_practically_a_vote_count():
    votes = np.array([[0, 0, 0, 2, 2, 4, 6, 6]])
    dist = council.distribution(votes, council.kernel(2.0, "deg"))
    assert dist[0] == pytest.approx([3 / 8, 0, 2 / 8, 0, 1 / 8, 0, 2 / 8, 0], abs=1e-100)
    assert dist[0, 1] > 0  # the Gaussian tail is still there, tiny


def test_step_sigma_spreads_each_vote_to_its_neighbours():
    dist = council.distribution(np.zeros((1, 8), dtype=int), council.kernel(2.0, "step"))[0]
    w1, w2 = math.exp(-0.5 * (1 / 2) ** 2), math.exp(-0.5 * 1.0)
    assert dist[1] / dist[0] == pytest.approx(w1)
    assert dist[7] / dist[0] == pytest.approx(w1)
    assert dist[2] / dist[0] == pytest.approx(w2)


def test_sampling_frequencies_match_the_distribution():
    rng = np.random.default_rng(9)
    probs = np.array([0.05, 0.3, 0.0, 0.15, 0.1, 0.0, 0.25, 0.15])
    draws = 400_000
    chosen = council.sample(np.tile(probs, (draws, 1)), rng.random(draws))
    freq = np.bincount(chosen, minlength=8) / draws
    # 5 standard errors of a binomial proportion
    tol = 5 * np.sqrt(probs * (1 - probs) / draws) + 1e-12
    assert np.all(np.abs(freq - probs) <= tol)
    assert freq[2] == 0 and freq[5] == 0


def test_sample_edges():
    probs = np.array([[0.5, 0.0, 0.5], [0.0, 0.0, 1.0]])
    assert council.sample(probs, np.array([0.0, 0.0])).tolist() == [0, 2]
    assert council.sample(probs, np.array([0.5, 0.999999])).tolist() == [2, 2]
    assert council.sample(probs, np.array([0.4999, 0.5])).tolist() == [0, 2]


def test_bad_sigma_unit_is_an_error():
    with pytest.raises(ValueError, match="sigma_unit"):
        council.kernel(2.0, "rad")


def test_modular_votes_clear_learners_recommend_their_own_direction():
    config = with_overrides(RobotConfig(), {"council.sigma_unit": "step"})
    method = ModularMethod(config, 1)
    block = np.zeros((1, 8), dtype=bool)
    block[0, [0, 1]] = True
    stage = StageInput(
        rows=np.array([0]),
        block=block,
        sensor_state=block.astype(np.int64),
        full_state=np.array([3]),
        ranges=np.full((1, 8), np.inf),
        kinds=np.zeros((1, 8), dtype=np.uint8),
        neighbour_state=np.zeros((1, 8), dtype=np.uint8),
        carrying=np.array([False]),
        course=np.array([0.0]),
        uniforms=np.array([[0.3, 0.3, 0.0, 0.5]]),
    )
    choice = method.decide(stage, learning=True)
    # blocked learners (untried) pick by their tie-break offset 0: heading 0
    assert choice.votes[0].tolist() == [0, 0, 2, 3, 4, 5, 6, 7]
    expected = algorithm_1([45.0 * v for v in choice.votes[0]], 2.0, True)
    assert choice.distribution[0] == pytest.approx(expected)
    assert choice.action[0] == council.sample(choice.distribution, np.array([0.5]))[0]


@pytest.mark.parametrize("credit", ["executed", "vote"])
def test_every_learner_gets_the_stage_reward(credit):
    config = with_overrides(RobotConfig(), {"council.credit": credit})
    method = ModularMethod(config, 2)
    states = np.array([[1, 0, 0, 0, 0, 0, 0, 1]])
    votes = np.array([[5, 1, 2, 3, 4, 5, 6, 2]])
    done = Transition(
        rows=np.array([1]),
        sensor_state=states,
        full_state=np.array([129]),
        action=np.array([2]),
        votes=votes,
        greedy=np.array([True]),
        reward=np.array([3.0]),
        utility=np.array([3.0]),
        duration=np.array([6.0]),
        next_full_state=np.array([0]),
    )
    method.learn(done)
    counts = method.learner.counts
    assert counts[0].sum() == 0  # robot 0 untouched
    arms = np.full(8, 2) if credit == "executed" else votes[0]
    for sensor in range(8):
        expected = np.zeros((2, 8), dtype=int)
        expected[states[0, sensor], arms[sensor]] = 1
        assert counts[1, sensor].tolist() == expected.tolist()
        # reward per unit time: 3 / 6
        assert method.learner.values[1, sensor, states[0, sensor], arms[sensor]] == 0.5


def test_modular_actions_follow_the_fused_distribution():
    rng = np.random.default_rng(21)
    config = with_overrides(RobotConfig(), {"council.sigma_unit": "step"})
    method = ModularMethod(config, 1)
    draws = 40_000
    block = np.zeros((draws, 8), dtype=bool)
    block[:, [0, 1, 5]] = True
    stage = StageInput(
        rows=np.zeros(draws, dtype=np.int64),
        block=block,
        sensor_state=block.astype(np.int64),
        full_state=np.full(draws, 0b100011),
        uniforms=rng.random((draws, 4)),
    )
    choice = method.decide(stage, learning=True)
    freq = np.bincount(choice.action, minlength=8) / draws
    expected = choice.distribution.mean(axis=0)
    assert np.abs(freq - expected).max() < 0.01  # 5 standard errors
    # untried blocked learners vote at random: all 8 headings occur
    assert (freq > 0.01).all()
