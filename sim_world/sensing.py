"""Vectorised sector range sensing for many robots in many square arenas at once.

`SensorModel` runs the sector model below (``sensor.model: sector``, the
default before issue 11) or the ARGoS Krembot plugin's ray-and-camera model
(``sensor.model: argos``, the default, `sim_world.argos_sensing`).

Sector model (docs/model.md, "World"): sensor k of a robot is a wedge with
its apex at the robot's centre, centred on heading + k * 45 deg and
``half_width`` wide on either side. It reads the distance from the robot's
body surface to the nearest point of any object lying inside the wedge,
which is exact for discs and walls:

- a wall is a line at perpendicular distance ``p`` whose normal makes an
  angle ``d`` with the nearest direction inside the wedge: the nearest point
  is ``p / cos(d)`` away (``d = 0`` when the normal is inside the wedge);
- a disc of radius R whose centre is D away and ``d`` off the nearest
  direction inside the wedge is in the wedge when ``D sin d < R`` and its
  nearest point there is ``D cos d - sqrt(R^2 - D^2 sin^2 d)`` away.

The nearest point in the wedge of the union of objects is the nearest of the
objects' nearest points, so no occlusion test is needed. Pucks lie flat and
are not sensed. All robots share one radius.

In the disc formula, with g the angle of the disc's centre off the sector's
centre, D sin(delta) and D cos(delta) are the larger of their values for the
sector's two edges (g >= 0 gives sin(g - hw) >= sin(-g - hw) and
cos(g - hw) >= cos(g + hw), and the mirror for g < 0); the disc is in the
wedge when that D cos(delta) is positive.

Cost: one compiled loop (`sim_world.kernels.sense_batch`) visits, for each
robot, the other robots of its world; a pair within reach (centres closer
than 2 radii + range) is tested in the 8 sectors, and the nearest is kept per
sector. Its numbers are those of the vectorised numpy formulation it
replaced (commit 5a5ab6b), bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_world.argos_sensing import sense_argos
from sim_world.kernels import sense_batch, sincos
from swarm_contracts import fmath
from swarm_contracts.types import KIND_NONE, KIND_ROBOT, KIND_WALL
from swarm_contracts.types import SENSORS as SECTORS

__all__ = ["Contacts", "Sensed", "SensorModel", "wrap_angle"]

TWO_PI = 2.0 * math.pi
_SECTOR_ANGLES = np.arange(SECTORS) * (TWO_PI / SECTORS)
_SECTOR_SIN, _SECTOR_COS = fmath.sincos(_SECTOR_ANGLES)  # e^{i k 45 deg}: every CPU's bits
# Observation.kinds is 2 * (in range) - (robot seen), which needs these values
if (KIND_NONE, KIND_ROBOT, KIND_WALL) != (0, 1, 2):
    raise RuntimeError("sim_world.sensing assumes kinds none 0, robot 1, wall 2")


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Angles (any shape, rad) wrapped into (-pi, pi]."""
    return math.pi - np.mod(math.pi - angle, TWO_PI)


@dataclass(frozen=True)
class Contacts:
    """Ordered pairs of touching robots (each pair appears once per member)."""

    rows: np.ndarray
    """(C,) row of the robot."""
    normals: np.ndarray
    """(C,) complex: unit vector (x + iy) from it towards the robot it touches."""


@dataclass(frozen=True)
class Sensed:
    """Sensor readings for B robots (see `swarm_contracts.types.Observation`)."""

    ranges: np.ndarray
    """(B, 8) m from the body surface, inf where nothing is in range."""
    kinds: np.ndarray
    """(B, 8) uint8: 0 none, 1 robot, 2 wall."""
    neighbour_heading: np.ndarray
    """(B, 8) rad, NaN where the kind is not robot."""
    neighbour_state: np.ndarray
    """(B, 8) uint8 LED state, 0 where the kind is not robot."""
    contacts: Contacts
    """Touching robot pairs (for the physics, not the robots)."""
    walls: np.ndarray
    """(B, 4) bool: touching the wall x = side, y = side, x = 0, y = 0."""


class SensorModel:
    """Senses `robots` robots in each of `worlds` square arenas of side `side` (m).

    `radius` is the robots' radius (m); `range_max` and `range_min` (m from
    the body surface), `half_width` (rad) and `clamp_below_min` are as in
    `sim_world.config.SensorConfig`. Bodies within `touch_margin` (m) of each
    other count as touching in `Sensed.contacts` and `Sensed.walls`.
    Two robots count as touching within `robot_touch_margin` instead, when given
    (negative: overlapping by more than its size; the push reading's hold-back).
    `model` is ``"sector"`` or ``"argos"`` (`sim_world.argos_sensing`). All
    lengths are physical; the ranges are reported divided by `report_scale`
    (the world's ``body_scale``).
    """

    def __init__(
        self,
        worlds: int,
        robots: int,
        side: float,
        radius: float,
        range_max: float,
        half_width: float,
        range_min: float = 0.0,
        clamp_below_min: bool = False,
        touch_margin: float = 0.0005,
        model: str = "sector",
        report_scale: float = 1.0,
        robot_touch_margin: float | None = None,
    ) -> None:
        if model not in ("sector", "argos"):
            raise ValueError(f"unknown sensor model {model!r} (known: sector, argos)")
        self.model, self.report_scale = model, report_scale
        self.worlds, self.robots, self.side, self.radius = worlds, robots, side, radius
        self.range_max, self.half_width = range_max, half_width
        self.range_min, self.clamp_below_min = range_min, clamp_below_min
        self.touch_margin = touch_margin
        robot_touch = touch_margin if robot_touch_margin is None else robot_touch_margin
        self._geometry = np.array(
            [
                side,
                radius,
                (2.0 * radius + range_max) ** 2,  # centre distance possibly in range
                (2.0 * radius + robot_touch) ** 2,  # touching
                float(fmath.cos(half_width)),
                float(fmath.sin(half_width)),
                range_max + radius,  # in range, from the observer's centre
                range_min if clamp_below_min else 0.0,
                radius + touch_margin,  # touching a wall
                # sectors either side of the bearing's that a disc apart from the
                # observer (asin(R / D) <= 30 deg) may reach: centres 45 deg apart,
                # the bearing at most 22.5 deg off its nearest sector's centre
                math.floor((half_width + math.radians(52.5)) / (TWO_PI / SECTORS) + 1e-6),
            ]
        )
        self._argos = np.array(
            [
                side,
                radius,
                range_max,
                float(fmath.cos(half_width)),
                (2.0 * radius + robot_touch) ** 2,
                (range_max + 1.5 * radius) ** 2,  # the plugin's camera range, from the centre
                range_min if clamp_below_min else 0.0,
                radius + touch_margin,
                # sectors either side of an LED's nearest one that it may also be in
                # (0 at 22.5 deg: an LED exactly on a boundary counts in one sector)
                max(0, math.ceil((half_width - math.radians(22.5)) / (TWO_PI / SECTORS) - 1e-9)),
                # a robot whose LEDs are within asin(ring / D) of its bearing, under
                # this, has them all in the 3 sectors nearest the bearing
                float(fmath.sin(math.radians(67.5) - half_width))
                if half_width < math.radians(67.5)
                else -1.0,
            ]
        )
        # e^{i k 45 deg}, e^{-i (k 45 deg + hw)}, e^{-i (k 45 deg - hw)}: real, imaginary
        left_sin, left_cos = fmath.sincos(_SECTOR_ANGLES + half_width)
        right_sin, right_cos = fmath.sincos(_SECTOR_ANGLES - half_width)
        self._units = tuple(
            np.ascontiguousarray(part)
            for part in (_SECTOR_COS, _SECTOR_SIN, left_cos, -left_sin, right_cos, -right_sin)
        )
        self._key_low = np.int64((1 << max(1, (robots - 1).bit_length())) - 1)
        rows = worlds * robots
        # each robot touches at most a handful of others; room for all pairs anyway
        most = rows * max(robots - 1, 1)
        self._contact_rows = np.empty(most, dtype=np.int64)
        self._contact_normals = np.empty((most, 2))

    def sense(self, xy: np.ndarray, theta: np.ndarray, led: np.ndarray) -> Sensed:
        """Readings for B robots: centres xy (B, 2) m, headings theta (B,) rad, LEDs (B,)."""
        rows = self.worlds * self.robots
        xy = np.ascontiguousarray(xy, dtype=np.float64)
        theta = np.ascontiguousarray(theta, dtype=np.float64)
        led = np.ascontiguousarray(led, dtype=np.uint8)
        if xy.shape != (rows, 2) or theta.shape != (rows,) or led.shape != (rows,):
            raise ValueError(
                f"sense: xy {xy.shape}, theta {theta.shape} and led {led.shape} must be "
                f"({rows}, 2), ({rows},) and ({rows},)"
            )
        ranges = np.empty((rows, SECTORS))
        kinds = np.empty((rows, SECTORS), dtype=np.uint8)
        heading = np.empty((rows, SECTORS))
        state = np.empty((rows, SECTORS), dtype=np.uint8)
        walls = np.empty((rows, 4), dtype=bool)
        out = (ranges, kinds, heading, state, walls, self._contact_rows, self._contact_normals)
        sin_t, cos_t = sincos(theta)
        if self.model == "argos":
            count = sense_argos(xy, theta, cos_t, sin_t, led, self.robots, self._argos, *out)
        else:
            count = sense_batch(
                xy, theta, cos_t, -sin_t, led, self.robots,
                self._geometry, *self._units, self._key_low, *out,
            )  # fmt: skip
        if self.report_scale != 1.0:
            ranges /= self.report_scale
        normals = self._contact_normals[:count].copy().view(complex).reshape(count)
        contacts = Contacts(self._contact_rows[:count].copy(), normals)
        return Sensed(ranges, kinds, heading, state, contacts, walls)
