"""What the world and the robots exchange: observations, commands and events.

Every array has one row per robot; in a `WorldBatch` the rows are flat and
world-major (row ``w * robots + i`` is robot i of world w), written B below.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal, NamedTuple

import numpy as np

__all__ = [
    "KIND_NONE",
    "KIND_ROBOT",
    "KIND_WALL",
    "LED_AVOIDING",
    "LED_CARRYING",
    "LED_OFF",
    "LED_SEARCHING",
    "SENSORS",
    "Command",
    "Event",
    "Events",
    "Observation",
]

SENSORS = 8
"""Range sensors (sectors) per robot: sensor i looks at i * 45 deg counter-clockwise from
the heading and covers +-22.5 deg. The robot's headings (its vectorial actions, a council
vote) are these 8 directions too."""

KIND_NONE = 0
"""`Observation.kinds`: nothing within range in this sector."""
KIND_ROBOT = 1
"""`Observation.kinds`: the nearest object in this sector is a robot."""
KIND_WALL = 2
"""`Observation.kinds`: the nearest object in this sector is a wall."""

LED_OFF = 0
"""LED state (`Command.led`, `Observation.neighbour_state`): off."""
LED_SEARCHING = 1
"""LED state: searching for pucks."""
LED_CARRYING = 2
"""LED state: carrying a puck."""
LED_AVOIDING = 3
"""LED state: avoiding a collision."""


@dataclass(frozen=True)
class Observation:
    """What every robot senses after a tick (arrays have B rows).

    The arrays belong to the caller: the world never changes them afterwards.
    """

    tick: int
    """The tick this observation belongs to (0 after reset)."""
    time: float
    """Simulated time, s (tick * dt)."""
    ranges: np.ndarray
    """(B, 8) float: sensor i's distance reading from the body surface, m; ``inf``
    where nothing is within range. Sensor i looks at i * 45 deg counter-clockwise
    from the heading. Under ``sensor.model: argos`` (the default) it is the distance
    along the sensor's ray, so a robot beside the ray is not ranged; under
    ``sector`` the nearest object anywhere in the 45-degree sector."""
    kinds: np.ndarray
    """(B, 8) uint8: what that object is (0 none, 1 robot, 2 wall)."""
    neighbour_heading: np.ndarray
    """(B, 8) float: the sensed robot's heading minus the observer's, rad, in
    (-pi, pi]; NaN where the kind is not robot."""
    neighbour_state: np.ndarray
    """(B, 8) uint8: the sensed robot's LED state (0 where the kind is not robot)."""
    pose: np.ndarray
    """(B, 3) float: x, y (m) and heading theta (rad, in (-pi, pi]) of each robot."""
    carrying: np.ndarray
    """(B,) bool: the robot carries a puck."""

    def select(self, rows: slice | np.ndarray) -> Observation:
        """The observation of `rows` only (same tick and time)."""
        return replace(
            self,
            ranges=self.ranges[rows],
            kinds=self.kinds[rows],
            neighbour_heading=self.neighbour_heading[rows],
            neighbour_state=self.neighbour_state[rows],
            pose=self.pose[rows],
            carrying=self.carrying[rows],
        )


@dataclass(frozen=True)
class Command:
    """What every robot asks of its motors and LEDs for the next tick (B rows).

    The world clamps speeds to the robot's limits (`sim_world.config.BodyConfig`).
    """

    linear: np.ndarray
    """(B,) float: forward speed, m/s (negative drives backwards)."""
    angular: np.ndarray
    """(B,) float: turn rate, rad/s, counter-clockwise positive."""
    led: np.ndarray
    """(B,) uint8: LED state shown to other robots' sensors (0..3, see LED_*)."""

    @classmethod
    def zeros(cls, rows: int) -> Command:
        """A command that stops `rows` robots with their LEDs off."""
        return cls(np.zeros(rows), np.zeros(rows), np.zeros(rows, dtype=np.uint8))

    @classmethod
    def concatenate(cls, commands: list[Command]) -> Command:
        """The rows of `commands`, one after the other."""
        return cls(
            linear=np.concatenate([c.linear for c in commands]),
            angular=np.concatenate([c.angular for c in commands]),
            led=np.concatenate([c.led for c in commands]),
        )


class Event(NamedTuple):
    """One pickup or delivery."""

    kind: Literal["pickup", "delivery"]
    """``"pickup"`` or ``"delivery"``."""
    tick: int
    """The tick it happened in (the tick of the observation returned with it)."""
    robot: int
    """The robot's row (in a batch: the flat row, world * robots + robot)."""
    x: float
    """Pickup: the puck's centre; delivery: the robot's centre; m."""
    y: float
    """As x, m."""
    base: int
    """Delivery: the base's index in the arena configuration; pickup: -1."""


@dataclass(frozen=True)
class Events:
    """What happened in one tick (arrays have B rows)."""

    picked_up: np.ndarray
    """(B,) bool: the robot picked a puck up this tick."""
    delivered: np.ndarray
    """(B,) bool: the robot dropped its puck inside a base this tick."""
    delivered_base: np.ndarray
    """(B,) int: index of the base delivered to, -1 where none."""
    records: list[Event] = field(default_factory=list)
    """The same events as records, in tick order: deliveries, then pickups, each in row order."""
