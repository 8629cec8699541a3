"""Hand-made observations for tests and examples (no world needed).

`FakeObservation` has the attributes of `sim_world.types.Observation`; use
`clear_observation` for a batch with nothing sensed and `sense` to put a
robot or a wall in a sensor.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .states import KIND_ROBOT, KIND_WALL, SENSORS


@dataclass
class FakeObservation:
    """An Observation-like record (see `sim_world.types.Observation` for the fields)."""

    tick: int
    time: float
    ranges: np.ndarray
    kinds: np.ndarray
    neighbour_heading: np.ndarray
    neighbour_state: np.ndarray
    pose: np.ndarray
    carrying: np.ndarray


def clear_observation(
    robots: int, tick: int = 0, dt: float = 0.1, pose: np.ndarray | None = None
) -> FakeObservation:
    """B robots sensing nothing, at `pose` (B, 3) (default: (0.5, 0.5, 0))."""
    if pose is None:
        pose = np.tile([0.5, 0.5, 0.0], (robots, 1))
    return FakeObservation(
        tick=tick,
        time=tick * dt,
        ranges=np.full((robots, SENSORS), np.inf),
        kinds=np.zeros((robots, SENSORS), dtype=np.uint8),
        neighbour_heading=np.full((robots, SENSORS), np.nan),
        neighbour_state=np.zeros((robots, SENSORS), dtype=np.uint8),
        pose=np.asarray(pose, dtype=float).copy(),
        carrying=np.zeros(robots, dtype=bool),
    )


def sense(
    obs: FakeObservation,
    row: int,
    sensor: int,
    distance: float,
    kind: int = KIND_ROBOT,
    heading: float = 0.0,
    led: int = 1,
) -> FakeObservation:
    """Put a robot (or a wall) at `distance` m in `sensor` of robot `row`; returns `obs`."""
    obs.ranges[row, sensor] = distance
    obs.kinds[row, sensor] = kind
    if kind == KIND_ROBOT:
        obs.neighbour_heading[row, sensor] = heading
        obs.neighbour_state[row, sensor] = led
    elif kind == KIND_WALL:
        obs.neighbour_heading[row, sensor] = np.nan
        obs.neighbour_state[row, sensor] = 0
    return obs
