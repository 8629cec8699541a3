"""Helpers shared by the learners: tie-broken argmax and epsilon-greedy choice."""

from __future__ import annotations

import functools

import numpy as np


def argmax_rotated(values: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Argmax over the last axis, ties broken by a per-row rotation.

    values (..., A); offsets (...) ints in 0..A-1. Among the maximal entries
    the first one at or after index `offsets` (cyclically) wins, so a robot's
    own uniform draw decides ties and no global RNG is used.
    """
    actions = values.shape[-1]
    index = _rotations(actions)[offsets]  # (..., A): each entry's place in the row's order
    best = values == np.maximum.reduce(values, axis=-1, keepdims=True)
    # smallest rotated index among the maxima
    return np.where(best, index, actions).argmin(axis=-1)


@functools.cache
def _rotations(actions: int) -> np.ndarray:
    """(A, A): row o gives each index's position when counting starts at o."""
    return (np.arange(actions)[None, :] - np.arange(actions)[:, None]) % actions


def offsets_from_uniform(uniforms: np.ndarray, actions: int) -> np.ndarray:
    """Tie-break offsets (M,) in 0..actions-1 from uniforms (M,) in [0, 1)."""
    return np.minimum((uniforms * actions).astype(np.int64), actions - 1)


def epsilon_greedy(
    values: np.ndarray, epsilon: float, uniforms: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Epsilon-greedy choice over values (M, A) with uniforms (M, 3) in [0, 1).

    uniforms[:, 0] decides exploring (< epsilon), uniforms[:, 1] the random
    action, uniforms[:, 2] ties among the greedy actions. Returns the
    actions (M,), whether each is a greedy action (M,) bool, and the choice
    distributions (M, A): (1 - epsilon) on the greedy action (ties share
    it equally, as the tie-break is uniform) plus epsilon / A everywhere.
    """
    actions = values.shape[1]
    greedy_action = argmax_rotated(values, offsets_from_uniform(uniforms[:, 2], actions))
    explore = uniforms[:, 0] < epsilon
    random_action = offsets_from_uniform(uniforms[:, 1], actions)
    chosen = np.where(explore, random_action, greedy_action)
    best = values == np.maximum.reduce(values, axis=1, keepdims=True)
    share = (1.0 - epsilon) / np.add.reduce(best, axis=1, keepdims=True)
    dist = best * share + epsilon / actions
    was_greedy = best[np.arange(len(chosen)), chosen]
    return chosen, was_greedy, dist
