"""Vectorised sector range sensing for many robots in many square arenas at once.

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

Cost: all ordered pairs of a world within reach are found on a dense
(worlds, N, N) grid; each pair is then tested only in the sectors its disc
can reach (about 1.4 per pair), and one scatter-min per (robot, sector)
keeps the nearest. Large work arrays are reused between calls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_world.config import SECTORS
from sim_world.types import KIND_NONE, KIND_ROBOT, KIND_WALL

__all__ = ["Contacts", "Sensed", "SensorModel", "wrap_angle"]

TWO_PI = 2.0 * math.pi
_SECTOR_ANGLES = np.arange(SECTORS) * (TWO_PI / SECTORS)
_SECTOR_UNITS = np.exp(1j * _SECTOR_ANGLES)  # e^{i k 45 deg}
_SECTOR_WIDTH = TWO_PI / SECTORS
_FEW_ROWS = 128  # walls(): up to this many rows, one gather beats four slices
_INF_KEY = np.array(np.inf).view(np.int64).item()  # bit pattern of +inf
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
    """Sensor readings for B robots (see `sim_world.types.Observation`)."""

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
    other count as touching in `Sensed.contacts` and `Sensed.walls`. Work
    arrays are kept between calls: one model serves one batch at a time.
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
    ) -> None:
        self.worlds, self.robots, self.side, self.radius = worlds, robots, side, radius
        self.range_max, self.half_width = range_max, half_width
        self.range_min, self.clamp_below_min = range_min, clamp_below_min
        self.touch_margin = touch_margin
        self._reach2 = (2.0 * radius + range_max) ** 2  # centre distance possibly in range
        self._touch2 = (2.0 * radius + touch_margin) ** 2
        self._cos_hw, self._sin_hw = math.cos(half_width), math.sin(half_width)
        self._half_sectors = (half_width + 1e-9) / _SECTOR_WIDTH
        # Long enough for any count of pairs (<= W N^2) or candidates (<= 9 per pair).
        self._arange = np.arange(9 * worlds * robots * robots + SECTORS)
        self._left = np.exp(-1j * (_SECTOR_ANGLES + half_width))  # by sector
        self._right = np.exp(-1j * (_SECTOR_ANGLES - half_width))
        rows = worlds * robots
        self._world_base = (np.arange(rows) - np.arange(rows) % robots)[:, None]
        index_bits = max(1, (robots - 1).bit_length())
        self._key_low = np.int64((1 << index_bits) - 1)
        self._key_high = np.int64(~((1 << index_bits) - 1))
        dense = (worlds, robots, robots)
        self._dz = np.empty(dense, dtype=complex)
        self._sq = np.empty((*dense[:2], 2 * robots))
        self._d2 = np.empty(dense)
        self._near = np.empty(dense, dtype=bool)
        self._dz_flat, self._d2_flat = self._dz.reshape(-1), self._d2.reshape(-1)
        self._near_flat = self._near.reshape(-1)
        # flat index of each robot's pair with itself, excluded from the pairs
        self._self_pairs = np.arange(rows) * robots + np.arange(rows) % robots
        # a dense cell's observer row and other robot's index (gathers beat divmod)
        self._obs_of, self._local_of = np.divmod(np.arange(rows * robots), robots)
        # sector k sees wall j through direction m = (2j - k) mod 8: (4, 8) indices
        self._wall_direction = (2 * np.arange(4)[:, None] - np.arange(SECTORS)) % SECTORS
        self._best = np.empty(rows * SECTORS, dtype=np.int64)

    def walls(self, xy: np.ndarray, unit: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Walls per sector: ((B, 8) distance from each robot's centre to the nearest
        wall point in the sector, m; (B, 4) distance to the walls x = side,
        y = side, x = 0, y = 0, m). `unit` is e^{-i theta}, (B,) complex.

        Wall j has its normal at j * 90 deg and sector k its centre at theta +
        k * 45 deg: their angle g is m * 45 deg - theta with m = (2j - k) mod 8,
        so eight directions per robot cover all pairs.
        """
        g = unit[:, None] * _SECTOR_UNITS  # e^{i g} for m = 0..7
        c, s = g.real, np.abs(g.imag)  # cos |g|, sin |g|
        # cos(max(|g| - hw, 0)); a wall 90 deg or more off the sector is not
        # in it and reads at least 1e12 times its distance, far out of range.
        cos_off = c * self._cos_hw
        cos_off += s * self._sin_hw
        cos_off = np.where(c >= self._cos_hw, 1.0, cos_off)
        np.maximum(cos_off, 1e-12, out=cos_off)
        inverse = np.divide(1.0, cos_off, out=cos_off)
        perp = np.concatenate((self.side - xy, xy), axis=1)  # (B, 4)
        if len(xy) <= _FEW_ROWS:  # fewer, larger numpy calls
            # (B, 4, 8): wall j's distance in sector k, through direction (2j - k) mod 8
            each = inverse[:, self._wall_direction]
            each *= perp[:, :, None]
            dist = np.minimum(each[:, 0], each[:, 1])
            np.minimum(dist, each[:, 2], out=dist)
            np.minimum(dist, each[:, 3], out=dist)
            return dist, perp
        # Sector k sees wall j through direction m = (2j - k) mod 8, which is
        # column (k + 7 - 2j) mod 8 of the reversed directions: a plain slice
        # of them written out twice (no gather: faster for many rows).
        twice = np.concatenate((inverse[:, ::-1], inverse[:, ::-1]), axis=1)
        dist = perp[:, 0:1] * twice[:, 7:15]
        for j, shift in ((1, 5), (2, 3), (3, 1)):
            np.minimum(dist, perp[:, j : j + 1] * twice[:, shift : shift + 8], out=dist)
        return dist, perp

    def _pairs(self, xy: np.ndarray) -> tuple[np.ndarray, ...]:
        # Ordered pairs (a, b), a != b, of one world within reach, sorted by a
        # then b: observer row, b's index in its world, offset b - a (complex,
        # m) and its squared length.
        n = self.robots
        z = xy.view(complex).reshape(self.worlds, n)
        np.subtract(z[:, None, :], z[:, :, None], out=self._dz)
        np.square(self._dz.view(float), out=self._sq)
        np.add(self._sq[..., 0::2], self._sq[..., 1::2], out=self._d2)
        np.less(self._d2, self._reach2, out=self._near)
        self._near_flat[self._self_pairs] = False
        flat = self._near_flat.nonzero()[0]
        return self._obs_of[flat], self._local_of[flat], self._dz_flat[flat], self._d2_flat[flat]

    def _candidates(self, frame: np.ndarray, d2: np.ndarray) -> tuple[np.ndarray, ...]:
        # For each pair, the sectors its disc may reach: those within hw + alpha
        # of its bearing, alpha = asin(R / D) being the disc's angular radius
        # (with a hair of margin, so these are a superset; the exact test
        # follows). Returns each candidate's pair and sector, pairs in order
        # and each pair's sectors counter-clockwise from its lowest.
        # Angles are in sector widths here; a span past 8 sectors only repeats one.
        bearing = np.arctan2(frame.imag, frame.real)  # what np.angle computes
        bearing *= 1.0 / _SECTOR_WIDTH
        ratio = self.radius / np.maximum(np.sqrt(d2), self.radius)  # <= 1
        spread = np.arcsin(ratio) * (1.0 / _SECTOR_WIDTH) + self._half_sectors
        low = np.ceil(bearing - spread)
        count = (np.floor(bearing + spread) - low).astype(np.intp) + 1
        pair = np.repeat(self._arange[: frame.size], count)
        first = np.cumsum(count) - count  # each pair's first candidate
        steps = self._arange[: pair.size] - first[pair]
        sector = (low.astype(np.intp)[pair] + steps) & (SECTORS - 1)
        return pair, sector

    def robots_seen(
        self, xy: np.ndarray, unit: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, Contacts]:
        """Nearest robot per sector: (B, 8) distance from the observer's centre to
        it (m; inf where none), (B, 8) its row (arbitrary where none), and the
        touching pairs. `unit` is e^{-i theta}, (B,) complex.

        Assumes no two bodies overlap by more than a radius (no centre inside
        another body), which the physics keeps far from happening.
        """
        obs, local, offset, d2 = self._pairs(xy)
        touch = ((d2 < self._touch2) & (d2 > 0.0)).nonzero()[0]
        contacts = Contacts(obs[touch], offset[touch] / np.sqrt(d2[touch]))
        best = self._best
        best.fill(_INF_KEY)
        frame = offset * unit[obs]  # the other's centre in the observer's frame
        pair, sector = self._candidates(frame, d2)
        if pair.size:
            self._nearest(best, frame, d2, obs, local, pair, sector)
        best = best.reshape(-1, SECTORS)
        dist = (best & self._key_high).view(np.float64)
        return dist, self._world_base + (best & self._key_low), contacts

    def _nearest(self, best, frame, d2, obs, local, pair, sector) -> None:
        # Scatter-min of the candidates' keys (distance and index) into best (B * 8,).
        # D sin(delta) and D cos(delta), delta being the angle from the other's
        # centre to the nearest direction inside the sector (delta <= 0: the
        # centre is inside), are the larger of their values for the sector's
        # two edges: with g the angle off the sector's centre, g >= 0 gives
        # sin(g - hw) >= sin(-g - hw) and cos(g - hw) >= cos(g + hw), and the
        # mirror for g < 0.
        at = frame[pair]
        left = at * self._left[sector]  # D e^{i(g - hw)}
        right = at * self._right[sector]  # D e^{i(g + hw)}
        off = np.maximum(left.imag, -right.imag)
        np.maximum(off, 0.0, out=off)  # D sin(delta), clipped
        off2 = np.multiply(off, off, out=off)
        r2 = self.radius * self.radius
        seen = off2 < r2
        seen &= np.maximum(left.real, right.real) > 0.0
        # Along the nearest direction the disc's near edge lies at D cos(delta)
        # - sqrt(R^2 - D^2 sin^2(delta)) (abs() only guards unseen entries).
        near = d2[pair] - off2
        np.sqrt(np.abs(near, out=near), out=near)
        inner = np.subtract(r2, off2, out=off2)
        near -= np.sqrt(np.abs(inner, out=inner), out=inner)
        # Nearest and its index in one reduction: non-negative doubles order
        # like their bit patterns, so the low bits can carry the other's index
        # (ties go to the lower index; the distance loses < 1e-12 relative).
        keys = near.view(np.int64)
        keys &= self._key_high
        keys |= local[pair]
        target = obs[pair] * SECTORS
        target += sector
        # unseen candidates (few: the candidates are nearly exact) get the initial
        # key, which leaves best as it is: cheaper than selecting the seen ones
        np.minimum.at(best, target, np.where(seen, keys, _INF_KEY))

    def sense(self, xy: np.ndarray, theta: np.ndarray, led: np.ndarray) -> Sensed:
        """Readings for B robots: centres xy (B, 2) m, headings theta (B,) rad, LEDs (B,)."""
        unit = np.exp(-1j * theta)  # e^{-i theta}
        wall, perp = self.walls(xy, unit)
        robot, which, contacts = self.robots_seen(xy, unit)
        centre = np.minimum(robot, wall)
        in_range = centre <= self.range_max + self.radius
        surface = np.subtract(centre, self.radius, out=centre)
        np.maximum(surface, self.range_min if self.clamp_below_min else 0.0, out=surface)
        ranges = np.where(in_range, surface, np.inf)
        robot_seen = robot <= wall  # a tie goes to the robot
        robot_seen &= in_range
        # kinds: 2 in range (wall), 1 robot seen, 0 none
        kinds = np.left_shift(in_range.view(np.uint8), 1)
        kinds -= robot_seen.view(np.uint8)
        # The other's heading relative to the observer's, wrapped into (-pi, pi]
        # (both headings are in it, so one turn either way suffices).
        turn = theta[which]
        turn -= theta[:, None]
        np.subtract(turn, TWO_PI, out=turn, where=turn > math.pi)
        turn += 0.0  # as the unconditional + 0.0 it replaces: -0.0 becomes 0.0
        np.add(turn, TWO_PI, out=turn, where=turn <= -math.pi)
        heading = np.where(robot_seen, turn, np.nan)
        state = led[which].astype(np.uint8, copy=False)
        state *= robot_seen
        walls = perp < self.radius + self.touch_margin
        return Sensed(ranges, kinds, heading, state, contacts, walls)
