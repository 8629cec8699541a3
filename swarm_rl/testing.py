"""Hand-made observations for tests and examples (no world needed).

`FakeObservation` has the attributes of `swarm_contracts.types.Observation`; use
`clear_observation` for a batch with nothing sensed, `sense` to put a robot
or a wall in a sensor, `scripted_observation` for a seeded sequence with
frequent collisions and `select_rows` for some robots of a batch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_contracts.types import KIND_ROBOT, KIND_WALL, SENSORS

DT = 0.1
"""The tick of these hand-made observations, s (their time is tick * DT): a robot batch
that reads them is given this dt, as an in-process run gives it its world's."""


@dataclass
class FakeObservation:
    """An Observation-like record (see `swarm_contracts.types.Observation` for the fields)."""

    tick: int
    time: float
    ranges: np.ndarray
    kinds: np.ndarray
    neighbour_heading: np.ndarray
    neighbour_state: np.ndarray
    pose: np.ndarray
    carrying: np.ndarray


def clear_observation(
    robots: int, tick: int = 0, dt: float = DT, pose: np.ndarray | None = None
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


def scripted_observation(tick: int, robots: int, seed: int = 1000) -> FakeObservation:
    """Tick `tick` of a seeded sequence for `robots` rows, independent of any command.

    Poses and carrying are random; about a third of the robots sense a robot in
    the collision radius (random sensor, heading and LED), some a wall.
    """
    rng = np.random.default_rng(seed + tick)
    obs = clear_observation(robots, tick)
    obs.pose[:] = rng.uniform([0.1, 0.1, -np.pi], [1.1, 1.1, np.pi], obs.pose.shape)
    obs.carrying[:] = rng.random(robots) < 0.4
    for row in range(robots):
        if rng.random() < 0.35:
            sense(obs, row, int(rng.integers(SENSORS)), 0.02, heading=rng.uniform(-3, 3), led=2)
        if rng.random() < 0.15:
            sense(obs, row, int(rng.integers(SENSORS)), 0.02, kind=KIND_WALL)
    return obs


def select_rows(obs: FakeObservation, rows: list[int]) -> FakeObservation:
    """The observation of the robots in `rows` only (copies)."""
    return FakeObservation(
        obs.tick,
        obs.time,
        obs.ranges[rows],
        obs.kinds[rows],
        obs.neighbour_heading[rows],
        obs.neighbour_state[rows],
        obs.pose[rows],
        obs.carrying[rows],
    )
