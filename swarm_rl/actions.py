"""Action spaces: what a chosen avoidance action makes the robot do.

Every action resolves, when its stage begins, to a heading relative to the
robot's heading at that moment; the robot then turns to it and drives at
cruise speed for the action's run time (docs/model.md).

- Vectorial (8 actions): action j is the heading ``j * 45`` degrees.
- Algorithmic (3 actions; paper Section 5.4):
  0 Repel: away from the sum of the unit bearings of the sensed robots;
  1 Dynamic Window: the free sector closest to the current heading;
  2 Aggression: the more invested robot holds its course, the other yields
    (Repel). Investment from what a robot shows on its LEDs: carrying (2)
    above searching (1); a robot shown avoiding (3) counts as searching (its
    own load is hidden); equal investment is settled by the robot's own
    draw, a fair coin (the robots cannot negotiate).
"""

from __future__ import annotations

import numpy as np

from swarm_contracts import fmath
from swarm_contracts.types import KIND_ROBOT, SENSORS

from .states import STEP

VECTORIAL_ACTIONS = SENSORS
ALGORITHMS = ("repel", "dynamic_window", "aggression")
REPEL, DYNAMIC_WINDOW, AGGRESSION = 0, 1, 2

_BEARINGS = np.arange(SENSORS) * STEP
_SIN, _COS = fmath.sincos(_BEARINGS)  # the same bits on every CPU (swarm_contracts.fmath)
# sensors by angular distance from straight ahead; ties go counter-clockwise first
_DW_ORDER = np.array([0, 1, 7, 2, 6, 3, 5, 4])
_DW_RANK = np.argsort(_DW_ORDER)
# LED state -> investment: off 0, searching 1, carrying 2, avoiding 1
_INVESTMENT = np.array([0, 1, 2, 1])


def vectorial_heading(actions: np.ndarray) -> np.ndarray:
    """Relative headings (M,) rad of vectorial actions (M,) in 0..7."""
    return actions * STEP


def repel(kinds: np.ndarray) -> np.ndarray:
    """Repel headings (M,) rad: away from the sum of the sensed robots' unit bearings.

    kinds (M, 8). With no robot sensed, or bearings that cancel, the robot
    turns around (pi).
    """
    robot = kinds == KIND_ROBOT
    # the sums in sensor order (a matrix product's order depends on the BLAS kernel)
    sx = np.where(robot[:, 0], _COS[0], 0.0)
    sy = np.where(robot[:, 0], _SIN[0], 0.0)
    for j in range(1, SENSORS):
        sx = sx + np.where(robot[:, j], _COS[j], 0.0)
        sy = sy + np.where(robot[:, j], _SIN[j], 0.0)
    cancel = np.sqrt(sx * sx + sy * sy) < 1e-9
    return np.where(cancel, np.pi, fmath.atan2(-sy, -sx))


def dynamic_window(ranges: np.ndarray, clearance: float) -> np.ndarray:
    """Dynamic Window sector indices (M,) in 0..7.

    ranges (M, 8) m. A sector is free when nothing is sensed within
    `clearance`; the free sector closest to straight ahead is chosen. When
    none is free, the sector with the most room (largest range) is chosen.
    """
    free = ranges > clearance
    rank = np.where(free, _DW_RANK[None, :], SENSORS)
    first = rank.argmin(axis=1)  # the sensor with the best rank
    # most room, ties broken by the same preference order
    room = ranges[:, _DW_ORDER]
    widest = _DW_ORDER[room.argmax(axis=1)]
    return np.where(free.any(axis=1), first, widest)


def aggression(
    block: np.ndarray,
    kinds: np.ndarray,
    neighbour_state: np.ndarray,
    carrying: np.ndarray,
    course: np.ndarray,
    coin: np.ndarray,
) -> np.ndarray:
    """Aggression headings (M,) rad: hold `course` (M,) rad if more invested, else Repel.

    block (M, 8) robots within the collision radius, neighbour_state (M, 8)
    their LED states, carrying (M,) bool, coin (M,) uniforms settling ties.
    """
    mine = np.where(carrying, 2, 1)
    theirs = np.where(block, _INVESTMENT[np.minimum(neighbour_state, 3)], 0).max(axis=1)
    hold = (mine > theirs) | ((mine == theirs) & (coin < 0.5))
    return np.where(hold, course, repel(kinds))


def algorithmic_heading(
    actions: np.ndarray,
    block: np.ndarray,
    ranges: np.ndarray,
    kinds: np.ndarray,
    neighbour_state: np.ndarray,
    carrying: np.ndarray,
    course: np.ndarray,
    coin: np.ndarray,
    clearance: float,
) -> np.ndarray:
    """Relative headings (M,) rad of algorithmic actions (M,) in 0..2."""
    heading = repel(kinds)
    window = dynamic_window(ranges, clearance) * STEP
    aggressive = aggression(block, kinds, neighbour_state, carrying, course, coin)
    heading = np.where(actions == DYNAMIC_WINDOW, window, heading)
    return np.where(actions == AGGRESSION, aggressive, heading)
