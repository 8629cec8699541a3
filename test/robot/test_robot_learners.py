"""The learners' update rules on hand-computed sequences, and learning small scripted tasks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarm_rl.learners import CTUCB1, QLearningCT, RLearning
from swarm_rl.learners.common import argmax_rotated, epsilon_greedy

ROW = np.array([0])


def _ucb_pull(learner: CTUCB1, state: int, arm: int, x: float) -> None:
    learner.update(ROW, np.array([[state]]), np.array([[arm]]), np.array([x]))


def test_ct_ucb1_update_is_an_exponentially_weighted_mean():
    learner = CTUCB1(1, 1, 2, 3, rate=0.1, exploration=1.0)
    _ucb_pull(learner, 1, 0, 2.0)  # first sample initialises: v = 2
    _ucb_pull(learner, 1, 0, 1.0)  # v = 2 + 0.1 (1 - 2) = 1.9
    _ucb_pull(learner, 1, 1, 0.5)
    _ucb_pull(learner, 1, 2, 1.5)
    assert learner.values[0, 0, 1] == pytest.approx([1.9, 0.5, 1.5])
    assert learner.counts[0, 0, 1].tolist() == [2, 1, 1]
    assert learner.counts[0, 0, 0].tolist() == [0, 0, 0]
    assert (learner.rate_min[0], learner.rate_max[0]) == (0.5, 2.0)


def test_ct_ucb1_choice_matches_hand_computed_scores():
    learner = CTUCB1(1, 1, 2, 3, rate=0.1, exploration=1.0)
    for arm, x in [(0, 2.0), (0, 1.0), (1, 0.5), (2, 1.5)]:
        _ucb_pull(learner, 1, arm, x)
    # n = 4, range = 2.0 - 0.5 = 1.5, bonus = 1.5 sqrt(2 ln 4 / n_a):
    # arm 0: 1.9 + 1.5 * 1.17741 = 3.666; arm 1: 0.5 + 2.49766 = 2.998;
    # arm 2: 1.5 + 2.49766 = 3.998
    scores = [1.9 + 1.5 * math.sqrt(2 * math.log(4) / 2), 0.5 + 1.5 * math.sqrt(2 * math.log(4))]
    assert scores[0] < 1.5 + 1.5 * math.sqrt(2 * math.log(4))
    state = np.array([[1]])
    for offset in range(3):
        offsets = np.array([[offset]])
        assert learner.choose(ROW, state, offsets, greedy=False).tolist() == [[2]]
        assert learner.choose(ROW, state, offsets, greedy=True).tolist() == [[0]]
    # untried arms come first, in the robot's own tie-break order
    for offset in range(3):
        chosen = learner.choose(ROW, np.array([[0]]), np.array([[offset]]), greedy=False)
        assert chosen.tolist() == [[offset]]


def test_ct_ucb1_tries_an_untried_arm_before_a_good_one():
    learner = CTUCB1(1, 1, 1, 3, rate=0.1, exploration=1.0)
    _ucb_pull(learner, 0, 0, 100.0)
    chosen = learner.choose(ROW, np.array([[0]]), np.array([[0]]), greedy=False)
    assert chosen.tolist() == [[1]]


def test_ct_ucb1_finds_the_best_arm_of_a_scripted_bandit():
    rng = np.random.default_rng(7)
    means = np.array([0.2, 0.5, 0.35, 0.8, 0.1, 0.6, 0.3, 0.45])
    learner = CTUCB1(1, 1, 1, 8, rate=0.1, exploration=1.0)
    pulls = np.zeros(8, dtype=int)
    for _ in range(3000):
        arm = learner.choose(ROW, np.array([[0]]), rng.integers(0, 8, (1, 1)), greedy=False)[0, 0]
        pulls[arm] += 1
        _ucb_pull(learner, 0, arm, means[arm] + rng.normal(0, 0.1))
    assert pulls.argmax() == 3
    assert pulls[3] > 0.5 * pulls.sum()
    greedy = learner.choose(ROW, np.array([[0]]), np.array([[0]]), greedy=True)
    assert greedy[0, 0] == 3


def test_r_learning_myopic_update_by_hand():
    learner = RLearning(1, 2, 2, alpha=0.1, beta=0.1, myopic=True)
    greedy = np.array([True])
    learner.update(ROW, np.array([0]), np.array([1]), np.array([2.0]), np.array([1]), greedy)
    # R(0,1) = 0 + 0.1 (2 - 0 - 0) = 0.2 ; rho = 0 + 0.1 (2 - 0) = 0.2
    assert learner.values[0, 0].tolist() == pytest.approx([0.0, 0.2])
    assert learner.rho[0] == pytest.approx(0.2)
    learner.update(ROW, np.array([0]), np.array([1]), np.array([1.0]), np.array([0]), ~greedy)
    # R(0,1) = 0.2 + 0.1 (1 - 0.2 - 0.2) = 0.26 ; exploratory step: rho unchanged
    assert learner.values[0, 0, 1] == pytest.approx(0.26)
    assert learner.rho[0] == pytest.approx(0.2)


def test_r_learning_full_update_by_hand():
    learner = RLearning(1, 2, 2, alpha=0.1, beta=0.1, myopic=False)
    learner.values[0] = [[0.5, 0.0], [1.0, 3.0]]
    learner.rho[0] = 0.4
    learner.update(
        ROW, np.array([0]), np.array([0]), np.array([2.0]), np.array([1]), np.array([True])
    )
    # R(0,0) = 0.5 + 0.1 (2 - 0.4 + 3 - 0.5) = 0.91
    # rho = 0.4 + 0.1 (2 - 0.4 + 3 - max R(0,.) = 0.5) = 0.81
    assert learner.values[0, 0, 0] == pytest.approx(0.91)
    assert learner.rho[0] == pytest.approx(0.81)


def test_q_learning_ct_update_by_hand():
    learner = QLearningCT(1, 2, 2, lam=0.05, discount_rate=0.02)
    learner.values[0] = [[1.0, 0.0], [2.0, 4.0]]
    learner.update(
        ROW, np.array([0]), np.array([0]), np.array([3.0]), np.array([1]), np.array([10.0])
    )
    alpha = 1 - math.exp(-0.05 * 10)
    target = 3.0 + math.exp(-0.02 * 10) * 4.0
    assert learner.values[0, 0, 0] == pytest.approx(1.0 + alpha * (target - 1.0))
    assert learner.values[0, 1].tolist() == [2.0, 4.0]


def test_q_learning_ct_learning_rate_grows_with_stage_duration():
    short = QLearningCT(1, 1, 1, lam=0.1, discount_rate=0.0)
    long = QLearningCT(1, 1, 1, lam=0.1, discount_rate=0.0)
    for learner, tau in ((short, 1.0), (long, 20.0)):
        learner.update(ROW, np.array([0]), np.array([0]), np.array([1.0]), np.array([0]), [tau])
    assert short.values[0, 0, 0] == pytest.approx(1 - math.exp(-0.1))
    assert long.values[0, 0, 0] == pytest.approx(1 - math.exp(-2.0))


def _scripted_task(learner, choose, update, steps: int, rng) -> None:
    """Two states, three actions. In state 0 action 2 pays 1.0, others 0.2; in state 1
    action 0 pays 0.8, others 0.0. The next state is random; rewards carry noise."""
    pay = np.array([[0.2, 0.2, 1.0], [0.8, 0.0, 0.0]])
    state = 0
    for _ in range(steps):
        action, greedy = choose(state, rng.random((1, 3)))
        reward = pay[state, action] + rng.normal(0, 0.05)
        nxt = int(rng.integers(0, 2))
        update(state, action, reward, nxt, greedy)
        state = nxt


@pytest.mark.parametrize("myopic", [True, False])
def test_r_learning_learns_a_small_scripted_task(myopic):
    learner = RLearning(1, 2, 3, alpha=0.1, beta=0.1, myopic=myopic)

    def choose(s, u):
        a, g, _ = learner.choose(ROW, np.array([s]), 0.1, u)
        return int(a[0]), g

    def update(s, a, r, nxt, g):
        learner.update(ROW, np.array([s]), np.array([a]), np.array([r]), np.array([nxt]), g)

    _scripted_task(learner, choose, update, 4000, np.random.default_rng(3))
    assert learner.values[0].argmax(axis=1).tolist() == [2, 0]
    # rho approaches the greedy policy's average reward per stage (0.9)
    assert learner.rho[0] == pytest.approx(0.9, abs=0.15)


def test_q_learning_ct_learns_a_small_scripted_task():
    learner = QLearningCT(1, 2, 3, lam=0.05, discount_rate=0.05)

    def choose(s, u):
        a, g, _ = learner.choose(ROW, np.array([s]), 0.1, u)
        return int(a[0]), g

    def update(s, a, r, nxt, g):
        learner.update(ROW, np.array([s]), np.array([a]), np.array([r]), np.array([nxt]), [5.0])

    _scripted_task(learner, choose, update, 4000, np.random.default_rng(4))
    assert learner.values[0].argmax(axis=1).tolist() == [2, 0]


def test_argmax_rotated_breaks_ties_from_the_offset():
    values = np.array([[1.0, 3.0, 3.0, 0.0, 3.0]] * 5)
    chosen = argmax_rotated(values, np.arange(5))
    assert chosen.tolist() == [1, 1, 2, 4, 4]


def test_epsilon_greedy_distribution_and_frequencies():
    rng = np.random.default_rng(11)
    values = np.tile([0.0, 2.0, 1.0, 2.0], (200_000, 1))
    chosen, greedy, dist = epsilon_greedy(values, 0.2, rng.random((200_000, 3)))
    assert dist[0] == pytest.approx([0.05, 0.45, 0.05, 0.45])
    freq = np.bincount(chosen, minlength=4) / len(chosen)
    assert freq == pytest.approx(dist[0], abs=0.005)
    assert greedy.tolist() == np.isin(chosen, [1, 3]).tolist()
