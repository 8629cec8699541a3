"""The bag figures' helpers: rolling means, robot colours, the render legend."""

from __future__ import annotations

import numpy as np

from swarm_harness.bag.plots import robot_colours, rolling_mean
from swarm_harness.bag.render import legend_handles


def test_rolling_mean_is_the_mean_of_the_last_values() -> None:
    values = np.array([1.0, 2.0, 3.0, 4.0, 10.0])
    np.testing.assert_allclose(rolling_mean(values, 2), [1.0, 1.5, 2.5, 3.5, 7.0])
    np.testing.assert_allclose(rolling_mean(values, 100), np.cumsum(values) / np.arange(1, 6))
    assert rolling_mean(np.array([]), 3).shape == (0,)


def test_36_robots_get_36_distinct_colours() -> None:
    colours = np.array(robot_colours(36))
    assert len({tuple(c) for c in colours.round(3)}) == 36
    # neighbours in index differ visibly (not a near-constant map)
    assert np.abs(np.diff(colours[:, :3], axis=0)).sum(axis=1).min() > 0.02


def test_the_legend_names_the_led_colours_and_the_scale() -> None:
    labels = [h.get_label() for h in legend_handles()]
    assert "robot, LEDs: searching" in labels and "robot, LEDs: carrying" in labels
    assert "10 cm" in labels and "puck" in labels and "base" in labels
