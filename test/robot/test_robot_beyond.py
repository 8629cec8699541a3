"""The readings beyond the paper (docs/model.md): progress reward, kind states, confidence."""

from __future__ import annotations

import numpy as np

from swarm_rl import council, rewards
from swarm_rl.config import RewardConfig
from swarm_rl.stages import StageBook
from swarm_rl.states import kind_states


def test_kind_states_tell_a_robot_from_a_wall() -> None:
    block = np.array([[True, False, False, True, False, False, False, False]])
    wall = np.array([[True, True, False, False, False, False, False, True]])
    assert kind_states(block, wall).tolist() == [[1, 2, 0, 1, 0, 0, 0, 2]]


def test_confidence_weights_give_fresh_learners_no_say() -> None:
    block = np.array([[True, True] + [False] * 6, [True] * 8])
    seen = np.zeros((2, 8))
    weights = council.confidence_weights(block, seen, 20.0)
    assert weights[0].tolist() == [0.0, 0.0] + [1.0] * 6 and weights[1].tolist() == [0.0] * 8
    sure = council.confidence_weights(block, np.full((2, 8), 20.0), 20.0)
    assert np.allclose(sure[0, :2], 2.0) and np.allclose(sure[1], 0.5)  # (8 / m) / 2
    kernel = council.kernel(2.0, "step")
    votes = np.array([[4, 4, 2, 3, 4, 5, 6, 7], [0, 1, 2, 3, 4, 5, 6, 7]])
    dist = council.weighted_distribution(votes, kernel, weights)
    assert np.allclose(dist[1], council.distribution(votes[1:], kernel)[0])  # no weight: plain
    assert np.allclose(dist.sum(axis=1), 1.0)


def test_the_progress_reward_is_the_displacement_along_the_course() -> None:
    book = StageBook(2, 0.1, RewardConfig(kind="progress"))
    assert book.tracks_progress and "start_xy" in book.arrays
    rows = np.array([0, 1])
    book.mark_course(rows, np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([0.0, np.pi / 2]))
    moved = book.progress(rows, np.array([[0.3, 0.4], [1.5, 0.8]]))
    assert np.allclose(moved, [0.3, -0.2])
    value = rewards.reward(RewardConfig(kind="progress"), moved, moved, rows, moved)
    assert np.array_equal(value, moved) and not rewards.is_rate(RewardConfig(kind="progress"))
    assert "start_xy" not in StageBook(2, 0.1, RewardConfig()).arrays  # the default: unchanged
