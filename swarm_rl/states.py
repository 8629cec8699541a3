"""State representations built from one tick's sensor readings.

Sensor i looks at ``i * 45`` degrees counter-clockwise from the heading. A
sensor is *blocked* when it senses a robot within the collision radius
(walls never count: they do not trigger learning).

- binary per-sensor state: 0 clear, 1 blocked (2 states per learner);
- extended per-sensor state: 0 clear, 1..8 the blocked sensor's robot's
  relative heading rounded to 45-degree steps, ``1 + round(h / 45 deg) mod 8``
  (9 states per learner);
- full boolean state: ``sum_i blocked_i * 2**i`` (256 states; bit i = sensor i).
"""

from __future__ import annotations

import numpy as np

from swarm_contracts.types import SENSORS

STEP = np.pi / 4.0
"""Angle between neighbouring sensors and between neighbouring headings, rad."""
_BITS = (1 << np.arange(SENSORS)).astype(np.int64)
_NEXT = (np.arange(SENSORS) + 1) % SENSORS  # the counter-clockwise neighbour of each sensor

STATES_PER_SENSOR = {"binary": 2, "extended": 9, "kind": 3}
FULL_STATES = 2**SENSORS


def binary_states(block: np.ndarray) -> np.ndarray:
    """Per-sensor binary states (M, 8) int64 from blocked (M, 8) bool."""
    return block.astype(np.int64)


def extended_states(block: np.ndarray, neighbour_heading: np.ndarray) -> np.ndarray:
    """Per-sensor extended states (M, 8) int64 in 0..8.

    `neighbour_heading` (M, 8) rad is the sensed robot's heading relative to
    the observer's (NaN where no robot); a blocked sensor's state is
    ``1 + round(heading / 45 deg) mod 8``.
    """
    steps = np.rint(np.nan_to_num(neighbour_heading) / STEP).astype(np.int64) % SENSORS
    return np.where(block, steps + 1, 0)


def kind_states(block: np.ndarray, wall: np.ndarray) -> np.ndarray:
    """Per-sensor kind states (M, 8) int64: 0 clear, 1 a robot within the collision radius,
    2 a wall within it (and no robot); beyond the paper (docs/model.md)."""
    return np.where(block, 1, np.where(wall, 2, 0)).astype(np.int64)


def full_state(block: np.ndarray) -> np.ndarray:
    """Full boolean state index (M,) int64 in 0..255: bit i set when sensor i is blocked."""
    return block.astype(np.int64) @ _BITS  # exact: integers


def robots_in_collision(block: np.ndarray, neighbour_heading: np.ndarray) -> np.ndarray:
    """n per row (M,): this robot plus the robots it senses within the collision radius.

    A nearby robot can fill two or three neighbouring sectors; those readings
    carry the same relative heading, so a run of neighbouring blocked sectors
    with one heading counts as one robot.
    """
    heading = np.where(block, neighbour_heading, np.nan)  # NaN never equals anything
    same_as_next = heading[:, _NEXT] == heading
    return 1 + np.add.reduce(block, axis=1) - np.add.reduce(same_as_next, axis=1)
