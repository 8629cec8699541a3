"""The ARGoS3 Krembot plugin's sensor model, compiled (numba): one ray per sensor, LED blobs.

Source: the public Krembot plugin for ARGoS3 (galk-opensource/krembot_sim, read
in the GitHub mirror yiftachn/krembot_sim_fork): ``krembot/src/krembot/rgba_sensor.cpp``
(per-sensor reading), ``argos3/src/plugins/robots/foot-bot/simulator/footbot_entity.cpp``
(geometry), ``argos3/src/plugins/robots/generic/simulator/proximity_default_sensor.cpp``
(the ray) and ``.../colored_blob_omnidirectional_camera_rotzonly_sensor.cpp`` (blobs).
The plugin's robot is a foot-bot body; its heights, below, are kept in units of
the body radius R, so the model has the same shape at any `body_scale`.

Per robot and sensor k (axis at heading + k * 45 deg):

- Range: one ray from the body surface along the axis, ``range_max`` long,
  stopped by the first robot body or wall; the reading is the distance along
  it (a body overlapping the ray's start reads 0). Nothing hit: inf.
- Blobs: every other robot carries 8 lit LEDs on a ring of radius
  ``LED_RING * R`` at its own heading + j * 45 deg, height ``LED_HEIGHT * R``.
  The observer's camera, at its centre and height ``CAMERA_HEIGHT * R``, sees
  an LED whose horizontal distance from the centre is under ``camera_range``
  (the plugin's ray range + 1.5 R) unless the 3-D segment from camera to LED
  passes through a robot body (a cylinder of radius R, height
  ``BODY_HEIGHT * R``, the LED's own robot included, the observer not). A seen
  LED belongs to sensor k when its bearing is within ``half_width`` of the
  axis; the nearest seen LED of the sector gives the robot seen there.
- Combination: a ray that hits within range reads kind robot when the camera
  sees a robot in that sector (its heading and LED state are reported), else
  wall; a ray that hits nothing reads kind none, whatever the camera sees.

The segment meets a body only where it is below the body's top, i.e. over its
last ``1 - T_TOP`` (the part nearest the LED), so the occlusion test is the 2-D
distance from the body's centre to that part of the segment.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sim_world.kernels import add_contact
from swarm_contracts import fmath
from swarm_contracts.types import SENSORS as SECTORS

__all__ = ["BODY_HEIGHT", "CAMERA_HEIGHT", "LED_HEIGHT", "LED_RING", "T_TOP", "sense_argos"]

_FOOTBOT_RADIUS = 0.085036758  # footbot_entity.cpp BODY_RADIUS, m
CAMERA_HEIGHT = 0.288699733 / _FOOTBOT_RADIUS  # OMNIDIRECTIONAL_CAMERA_ELEVATION, in R
BODY_HEIGHT = 0.146899733 / _FOOTBOT_RADIUS  # BODY_HEIGHT, in R
LED_HEIGHT = 0.085 / _FOOTBOT_RADIUS  # LED_RING_ELEVATION, in R
LED_RING = (_FOOTBOT_RADIUS + 0.005) / _FOOTBOT_RADIUS  # LED_RING_RADIUS, in R
T_TOP = (CAMERA_HEIGHT - BODY_HEIGHT) / (CAMERA_HEIGHT - LED_HEIGHT)
"""Fraction of the camera-to-LED segment above the top of any body."""
_TWO_PI = 2.0 * math.pi
_TAN_22_5 = math.sqrt(2.0) - 1.0  # tan 22.5 deg, from exact operations (swarm_contracts.fmath)
_NEAREST_FIRST = np.array([0, 1, -1, 2, -2, 3, -3, 4])
_AXES = np.stack(fmath.sincos(np.arange(8) * (math.pi / 4))[::-1], axis=1)  # (cos, sin)


@njit(cache=True)
def _wrap(angle):
    # into (-pi, pi]
    return math.pi - ((math.pi - angle) % _TWO_PI)


@njit(cache=True)
def _ray_walls(x, y, ux, uy, side):
    # distance along the unit ray from (x, y) inside the square to its boundary
    best = np.inf
    if ux > 0.0:
        best = min(best, (side - x) / ux)
    elif ux < 0.0:
        best = min(best, -x / ux)
    if uy > 0.0:
        best = min(best, (side - y) / uy)
    elif uy < 0.0:
        best = min(best, -y / uy)
    return best


@njit(cache=True)
def _ray_robots(xy, hx, hy, a, near, near_d2, count, radius, hits):
    """Distance along each sensor's ray, from the body surface, to the nearest robot
    body into `hits` (8,): 0 if one overlaps the ray's start, inf if none is hit."""
    r2 = radius * radius
    hits[:] = np.inf
    ax, ay = xy[a, 0], xy[a, 1]
    for i in range(count):
        b = near[i]
        dx, dy = xy[b, 0] - ax, xy[b, 1] - ay
        along, across = dx * hx + dy * hy, dy * hx - dx * hy  # the observer's frame
        if near_d2[i] >= 4.0 * r2:  # apart: within 30 deg of a ray's line to be hit
            first, tested = _nearest_sector(along, across) - 1, 3
        else:
            first, tested = 0, SECTORS
        for step in range(tested):
            k = (first + step) & (SECTORS - 1)
            u = along * _AXES[k, 0] + across * _AXES[k, 1]  # the ray's frame
            v = across * _AXES[k, 0] - along * _AXES[k, 1]
            if (u - radius) ** 2 + v * v <= r2:
                hits[k] = 0.0
            elif v * v < r2 and u > radius:
                hit = u - math.sqrt(r2 - v * v) - radius
                if hit < hits[k]:
                    hits[k] = hit


@njit(cache=True)
def _occluded(xy, near, count, cx, cy, lx, ly, r2):
    # the camera-to-LED segment's part below the bodies' tops meets a body? Only
    # bodies near the observer can: that part is within the camera's range.
    px, py = cx + T_TOP * (lx - cx), cy + T_TOP * (ly - cy)
    sx, sy = lx - px, ly - py
    s2 = sx * sx + sy * sy
    for i in range(count):
        o = near[i]
        ox, oy = xy[o, 0] - px, xy[o, 1] - py
        t = (ox * sx + oy * sy) / s2 if s2 > 0.0 else 0.0
        t = min(max(t, 0.0), 1.0)
        dx, dy = ox - t * sx, oy - t * sy
        if dx * dx + dy * dy < r2:
            return True
    return False


@njit(cache=True)
def _led_positions(xy, cos_t, sin_t, ring):
    """(B, 8, 2) centres of every robot's LEDs: at its heading + j * 45 deg, `ring` out."""
    out = np.empty((xy.shape[0], SECTORS, 2))
    for b in range(xy.shape[0]):
        c, s = ring * cos_t[b], ring * sin_t[b]
        for j in range(SECTORS):
            out[b, j, 0] = xy[b, 0] + (c * _AXES[j, 0] - s * _AXES[j, 1])
            out[b, j, 1] = xy[b, 1] + (c * _AXES[j, 1] + s * _AXES[j, 0])
    return out


@njit(cache=True)
def _nearest_sector(along, across):
    # the sector whose axis is nearest the bearing of (along, across), by comparisons
    x, y = abs(along), abs(across)
    if y <= x * _TAN_22_5:
        return 0 if along > 0.0 else 4
    if x <= y * _TAN_22_5:
        return 2 if across > 0.0 else 6
    if across > 0.0:
        return 1 if along > 0.0 else 3
    return 7 if along > 0.0 else 5


@njit(cache=True)
def _blobs(xy, leds, hx, hy, a, near, near_d2, count, geometry, span, blob_d2, blob_row):
    """Nearest seen LED per sector of observer a (heading unit (hx, hy)): squared
    distance and robot row (-1: none). `near` holds the robots near a, nearest first."""
    radius, cos_hw, camera2, skip_sin = geometry[1], geometry[3], geometry[5], geometry[9]
    r2, ring = radius * radius, LED_RING * radius
    cos2 = cos_hw * cos_hw
    ax, ay = xy[a, 0], xy[a, 1]
    blob_d2[:] = np.inf
    blob_row[:] = -1
    seen_reach = math.sqrt(camera2) + ring
    for i in range(count):
        b = near[i]
        nearest = math.sqrt(near_d2[i]) - ring  # no LED of b, or of robots after it, is nearer
        if near_d2[i] >= seen_reach * seen_reach or (
            nearest > 0.0 and nearest * nearest > blob_d2.max()
        ):
            break
        dx, dy = xy[b, 0] - ax, xy[b, 1] - ay
        if ring < (nearest + ring) * skip_sin:  # all of b's LEDs are in 3 sectors
            k = _nearest_sector(dx * hx + dy * hy, dy * hx - dx * hy)
            worst = max(blob_d2[(k - 1) & 7], blob_d2[k], blob_d2[(k + 1) & 7])
            if nearest > 0.0 and nearest * nearest > worst:
                continue
        # b's LEDs nearest the observer first: farther ones then rarely need the
        # occlusion test (the result does not depend on the order)
        ex, ey = leds[b, 0, 0] - xy[b, 0], leds[b, 0, 1] - xy[b, 1]  # b's heading, ring long
        facing = _nearest_sector(-dx * ex - dy * ey, dx * ey - dy * ex)
        for m in range(SECTORS):
            j = (facing + _NEAREST_FIRST[m]) & (SECTORS - 1)
            vx, vy = leds[b, j, 0] - ax, leds[b, j, 1] - ay
            d2 = vx * vx + vy * vy
            if not d2 < camera2:
                continue
            along, across = vx * hx + vy * hy, vy * hx - vx * hy  # the observer's frame
            k0 = _nearest_sector(along, across)
            for step in range(-span, span + 1):
                k = (k0 + step) & (SECTORS - 1)
                dot = along * _AXES[k, 0] + across * _AXES[k, 1]
                inside = dot > 0.0 and dot * dot >= d2 * cos2 if cos_hw > 0.0 else dot >= 0.0
                if not (inside and d2 < blob_d2[k]):
                    continue
                if not _occluded(xy, near, count, ax, ay, leds[b, j, 0], leds[b, j, 1], r2):
                    blob_d2[k] = d2
                    blob_row[k] = b


@njit(cache=True)
def _near(xy, first, robots, a, reach2, near, near_d2, touch2, rows, normals, contacts):
    """The other robots of a's world whose centres are within sqrt(reach2) of a's,
    into `near` nearest first (ties: lower row first), and the touching pairs
    (the same pairs and normals as sim_world.kernels.sense_batch) appended to
    `rows` and `normals`. Returns the count of near robots and of contacts."""
    ax, ay = xy[a, 0], xy[a, 1]
    count = 0
    for b in range(first, first + robots):
        if b == a:
            continue
        dx, dy = xy[b, 0] - ax, xy[b, 1] - ay
        d2 = dx * dx + dy * dy
        if not d2 < reach2:
            continue
        if d2 < touch2 and d2 > 0.0:
            contacts = add_contact(a, dx, dy, d2, rows, normals, contacts)
        i = count
        while i > 0 and near_d2[i - 1] > d2:  # insertion sort, stable
            near[i], near_d2[i] = near[i - 1], near_d2[i - 1]
            i -= 1
        near[i], near_d2[i] = b, d2
        count += 1
    return count, contacts


@njit(cache=True)
def sense_argos(
    xy,  # (B, 2) centres, m
    theta,  # (B,) headings in (-pi, pi], rad
    cos_t,  # (B,) cos(theta) (swarm_contracts.fmath: the same bits on every CPU)
    sin_t,  # (B,) sin(theta)
    led,  # (B,) uint8
    robots,  # robots per world
    geometry,  # (side, radius, range_max, cos(half_width), touch2, camera_range^2,
    #             floor, touch_wall, span, skip_sin): see SensorModel.__init__
    ranges,  # out (B, 8) float64, from the body surface
    kinds,  # out (B, 8) uint8
    heading,  # out (B, 8) float64
    state,  # out (B, 8) uint8
    walls,  # out (B, 4) bool
    contact_rows,  # out (>= contacts,) int64
    contact_normals,  # out (>= contacts, 2)
):
    """Readings of every robot of a batch (module docstring); returns the touching pairs."""
    side, radius, range_max = geometry[0], geometry[1], geometry[2]
    touch2, floor, touch_wall = geometry[4], geometry[6], geometry[7]
    span = int(geometry[8])  # sectors either side of an LED's nearest one to test
    leds = _led_positions(xy, cos_t, sin_t, LED_RING * radius)
    # robots that can matter to an observer: rays (range_max + 2 R), LEDs in the
    # camera's range and bodies occluding them (camera range + LED ring + R)
    reach = math.sqrt(geometry[5]) + (LED_RING + 1.0) * radius
    reach2 = max(reach, range_max + 2.0 * radius) ** 2
    near = np.empty(robots, dtype=np.int64)
    near_d2 = np.empty(robots)
    hits = np.empty(SECTORS)
    blob_d2 = np.empty(SECTORS)
    blob_row = np.empty(SECTORS, dtype=np.int64)
    contacts = 0
    for a in range(xy.shape[0]):
        ax, ay = xy[a, 0], xy[a, 1]
        first = a - a % robots
        walls[a, 0], walls[a, 1] = side - ax < touch_wall, side - ay < touch_wall
        walls[a, 2], walls[a, 3] = ax < touch_wall, ay < touch_wall
        hx, hy = cos_t[a], sin_t[a]
        count, contacts = _near(
            xy, first, robots, a, reach2, near, near_d2, touch2, contact_rows, contact_normals,
            contacts,
        )  # fmt: skip
        _blobs(xy, leds, hx, hy, a, near, near_d2, count, geometry, span, blob_d2, blob_row)
        _ray_robots(xy, hx, hy, a, near, near_d2, count, radius, hits)
        for k in range(SECTORS):
            ux = hx * _AXES[k, 0] - hy * _AXES[k, 1]  # the sensor's axis
            uy = hx * _AXES[k, 1] + hy * _AXES[k, 0]
            sx, sy = ax + radius * ux, ay + radius * uy  # the ray starts on the body surface
            inside = 0.0 <= sx <= side and 0.0 <= sy <= side
            hit = _ray_walls(sx, sy, ux, uy, side) if inside else 0.0
            hit = min(hit, hits[k])
            seen = blob_row[k]
            if hit <= range_max:
                ranges[a, k] = max(hit, floor)
                kinds[a, k] = 1 if seen >= 0 else 2
            else:
                ranges[a, k] = np.inf
                kinds[a, k] = 0
            if hit <= range_max and seen >= 0:
                heading[a, k] = _wrap(theta[seen] - theta[a])
                state[a, k] = led[seen]
            else:
                heading[a, k] = np.nan
                state[a, k] = 0
    return contacts
