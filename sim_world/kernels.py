"""Compiled (numba) loops of the world's tick: sector sensing and puck reach.

Each kernel is one plain loop over a batch, compiled once per machine and
cached beside this file (numba's ``cache=True``). The geometry is explained
in `sim_world.sensing`; here it is only carried out, pair by pair.

Arithmetic is exactly IEEE-754 double, without fast-math and without the
compiler fusing a multiply and an add. The one fused operation is written
out: a complex product is ``re = fma(ar, br, -(ai bi))``, ``im = fma(ar, bi,
ai br)``, the formula numpy's SIMD loops use for complex multiplication on
FMA machines. Results therefore do not depend on the CPU the kernel was
compiled for, and equal the numpy formulation this module replaced bit for
bit (checked by ``bench/digest.py --check bench/digest_golden.txt``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.extending import intrinsic

from swarm_contracts import fmath
from swarm_contracts.types import SENSORS as SECTORS

__all__ = [
    "clamp_commands",
    "deliveries",
    "first_free",
    "hold_back",
    "nearest_puck",
    "puck_reach",
    "sense_batch",
    "sincos",
]

_SIN_SERIES, _COS_SERIES = fmath._SIN_SERIES, fmath._COS_SERIES
_PIO2 = (fmath._PIO2_1, fmath._PIO2_2, fmath._PIO2_3)
_TWO_OVER_PI = fmath._TWO_OVER_PI


@njit(cache=True)
def sincos(x):
    """(sin x, cos x) of a (B,) float64 array: fmath.sincos's operations, element by element.

    The same IEEE operations in the same order as fmath.sincos's array form
    (no fused multiply-add), hence the same bits (test_cpu_independence), in
    one loop without its temporary arrays.
    """
    rows = x.shape[0]
    sin, cos = np.empty(rows), np.empty(rows)
    p1, p2, p3 = _PIO2
    for i in range(rows):
        v = x[i]
        k = np.rint(v * _TWO_OVER_PI)
        r = ((v - k * p1) - k * p2) - k * p3
        z = r * r
        ps = _SIN_SERIES[0]
        for j in range(1, _SIN_SERIES.shape[0]):
            ps = ps * z + _SIN_SERIES[j]
        pc = _COS_SERIES[0]
        for j in range(1, _COS_SERIES.shape[0]):
            pc = pc * z + _COS_SERIES[j]
        s = r + r * z * ps
        c = 1.0 + z * pc
        quadrant = np.int64(k) & 3
        if quadrant == 0:
            sin[i], cos[i] = s, c
        elif quadrant == 1:
            sin[i], cos[i] = c, -s
        elif quadrant == 2:
            sin[i], cos[i] = -s, -c
        else:
            sin[i], cos[i] = -c, s
    return sin, cos


_TWO_PI = 2.0 * math.pi
_TAN_22_5 = math.sqrt(2.0) - 1.0  # tan 22.5 deg, from exact operations (swarm_contracts.fmath)
_INF_BITS = np.int64(np.array(np.inf).view(np.int64).item())


@njit(cache=True)
def clamp_commands(
    linear, angular, led, max_linear, max_angular, max_led, out_linear, out_angular
):
    """Check and clamp one tick's commands (float64, float64, uint8 rows) in one pass.

    Returns 0 when every entry is usable, with the speeds clamped to
    +-max_linear and +-max_angular written to the outputs (``max(min)``, as
    numpy's maximum then minimum: the same values, signed zeros included);
    1 if a linear speed is not finite, 2 if an angular one is not, 3 if an
    LED state exceeds `max_led` (the first problem in that order).
    """
    rows = linear.shape[0]
    for i in range(rows):
        if not math.isfinite(linear[i]):
            return 1
    for i in range(rows):
        if not math.isfinite(angular[i]):
            return 2
    for i in range(rows):
        if led[i] > max_led:
            return 3
    for i in range(rows):
        v = linear[i]
        v = v if v > -max_linear else -max_linear
        out_linear[i] = v if v < max_linear else max_linear
        w = angular[i]
        w = w if w > -max_angular else -max_angular
        out_angular[i] = w if w < max_angular else max_angular
    return 0


@intrinsic
def _fma(typingctx, a, b, c):
    """a * b + c with one rounding (LLVM's llvm.fma: exact on any CPU)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        return builder.fma(*args)

    return sig, codegen


@njit(cache=True, inline="always")
def _cmul(ar, ai, br, bi):
    return _fma(ar, br, -(ai * bi)), _fma(ar, bi, ai * br)


@njit(cache=True)
def add_contact(a, dx, dy, d2, rows, normals, contacts):
    """Append robot a's touching pair, unit normal (dx, dy) / sqrt(d2) (divided as numpy
    divides complex by real), to `rows` and `normals`; returns the new contact count."""
    distance = math.sqrt(d2)
    rat = 0.0 / distance
    scale = 1.0 / (distance + 0.0 * rat)
    rows[contacts] = a
    normals[contacts, 0] = (dx + dy * rat) * scale
    normals[contacts, 1] = (dy - dx * rat) * scale
    return contacts + 1


@njit(cache=True)
def sense_batch(
    xy,  # (B, 2) centres, m
    theta,  # (B,) headings in (-pi, pi], rad
    unit_re,  # (B,) cos(theta)
    unit_im,  # (B,) -sin(theta): e^{-i theta}
    led,  # (B,) uint8
    robots,  # robots per world
    geometry,  # (side, radius, reach2, touch2, cos_hw, sin_hw, in_range, floor,
    #             touch_wall, span): see SensorModel.__init__
    sector_re,  # (8,) e^{i k 45 deg}
    sector_im,
    left_re,  # (8,) e^{-i(k 45 deg + hw)}
    left_im,
    right_re,  # (8,) e^{-i(k 45 deg - hw)}
    right_im,
    key_low,  # mask of the index bits of a key
    ranges,  # out (B, 8) float64
    kinds,  # out (B, 8) uint8
    heading,  # out (B, 8) float64
    state,  # out (B, 8) uint8
    walls,  # out (B, 4) bool
    contact_rows,  # out (>= contacts,) int64
    contact_normals,  # out (>= contacts, 2): unit vector towards the touched robot
):
    """Readings of every robot of a batch; returns the number of touching pairs."""
    side, radius, reach2, touch2 = geometry[0], geometry[1], geometry[2], geometry[3]
    cos_hw, sin_hw = geometry[4], geometry[5]
    in_range_max, floor, touch_wall = geometry[6], geometry[7], geometry[8]
    span = int(geometry[9])  # sectors either side of the bearing's to test
    apart2 = 4.0 * radius * radius
    key_high = ~key_low
    r2 = radius * radius
    rows = xy.shape[0]
    inverse = np.empty(SECTORS)
    perp = np.empty(4)
    best = np.empty(SECTORS, dtype=np.int64)
    contacts = 0
    for a in range(rows):
        ax, ay = xy[a, 0], xy[a, 1]
        ur, ui = unit_re[a], unit_im[a]
        # walls: direction m = 0..7 is at m * 45 deg - theta from the observer
        for m in range(SECTORS):
            c, s = _cmul(ur, ui, sector_re[m], sector_im[m])
            s = abs(s)
            # cos(max(|g| - hw, 0)); a wall 90 deg or more off the sector is not
            # in it and reads at least 1e12 times its distance, far out of range
            off = 1.0 if c >= cos_hw else c * cos_hw + s * sin_hw
            if off < 1e-12:
                off = 1e-12
            inverse[m] = 1.0 / off
        perp[0], perp[1], perp[2], perp[3] = side - ax, side - ay, ax, ay
        for j in range(4):
            walls[a, j] = perp[j] < touch_wall
        # robots: each other robot of the world within reach, in index order, by
        # the exact disc-in-wedge test in the sectors its disc may reach. The
        # nearest per sector and its index travel as one int64 key: a
        # non-negative double orders like its bit pattern, so its low bits can
        # carry the index (a tie goes to the lower index; the distance loses
        # under 1e-12 of itself)
        best[:] = _INF_BITS
        first = a - a % robots
        for b in range(first, first + robots):
            if b == a:
                continue
            dx, dy = xy[b, 0] - ax, xy[b, 1] - ay
            d2 = dx * dx + dy * dy
            if not d2 < reach2:
                continue
            if d2 < touch2 and d2 > 0.0:
                contacts = add_contact(a, dx, dy, d2, contact_rows, contact_normals, contacts)
            fr, fi = _cmul(dx, dy, ur, ui)  # the other's centre in the observer's frame
            # Only sectors near the bearing can hold the disc: it is within
            # hw + asin(R / D) of a sector it is in, asin(R / D) <= 30 deg
            # for bodies apart (D >= 2R). k0 is the sector whose centre is
            # nearest the bearing (by comparisons; near a boundary either is fine).
            if d2 >= apart2 and span < 4:
                along, across = abs(fr), abs(fi)
                if across <= along * _TAN_22_5:
                    k0 = 0 if fr > 0.0 else 4
                elif along <= across * _TAN_22_5:
                    k0 = 2 if fi > 0.0 else 6
                elif fi > 0.0:
                    k0 = 1 if fr > 0.0 else 3
                else:
                    k0 = 7 if fr > 0.0 else 5
                first_k, tested = k0 - span, 2 * span + 1
            else:
                first_k, tested = 0, SECTORS
            for step in range(tested):
                k = (first_k + step) & (SECTORS - 1)
                lr, li = _cmul(fr, fi, left_re[k], left_im[k])  # D e^{i(g - hw)}
                rr, ri = _cmul(fr, fi, right_re[k], right_im[k])  # D e^{i(g + hw)}
                off = li if li > -ri else -ri
                if off < 0.0:
                    off = 0.0
                off2 = off * off
                if not (off2 < r2 and (lr if lr > rr else rr) > 0.0):
                    continue
                near = math.sqrt(abs(d2 - off2)) - math.sqrt(abs(r2 - off2))
                key = (np.float64(near).view(np.int64) & key_high) | (b - first)
                if key < best[k]:
                    best[k] = key
        # fuse: the nearer of robot and wall per sector (a tie goes to the robot)
        for k in range(SECTORS):
            wall = perp[0] * inverse[(8 - k) & 7]
            for j in range(1, 4):
                each = perp[j] * inverse[(2 * j - k) & 7]
                if each < wall:
                    wall = each
            robot = np.int64(best[k] & key_high).view(np.float64)
            centre = robot if robot < wall else wall
            in_range = centre <= in_range_max
            surface = centre - radius
            if surface < floor:
                surface = floor
            seen = in_range and robot <= wall
            ranges[a, k] = surface if in_range else np.inf
            kinds[a, k] = (2 if in_range else 0) - (1 if seen else 0)
            if seen:
                other = first + (best[k] & key_low)
                turn = theta[other] - theta[a]
                if turn > math.pi:
                    turn -= _TWO_PI
                turn += 0.0
                if turn <= -math.pi:
                    turn += _TWO_PI
                heading[a, k] = turn
                state[a, k] = led[other]
            else:
                heading[a, k] = np.nan
                state[a, k] = 0
    return contacts


@njit(cache=True)
def hold_back(velocity, contact_rows, contact_normals, walls, out):
    """`out` (B, 2): the velocities (B, 2) less their parts into the bodies touched
    (see `sim_world.world.WorldBatch._hold_back`)."""
    rows = velocity.shape[0]
    into_x = np.zeros(rows)
    into_y = np.zeros(rows)
    for c in range(contact_rows.shape[0]):  # in order, as a bincount adds them
        row = contact_rows[c]
        nx, ny = contact_normals[c, 0], contact_normals[c, 1]
        into = velocity[row, 0] * nx + velocity[row, 1] * ny
        if into < 0.0:
            into = 0.0
        into_x[row] += into * nx
        into_y[row] += into * ny
    for row in range(rows):
        vx, vy = velocity[row, 0], velocity[row, 1]
        ox, oy = vx - into_x[row], vy - into_y[row]
        # walls x = side, y = side (positive), x = 0, y = 0 (negative)
        if (walls[row, 0] and ox > 0.0) or (walls[row, 2] and ox < 0.0):
            ox = 0.0
        if (walls[row, 1] and oy > 0.0) or (walls[row, 3] and oy < 0.0):
            oy = 0.0
        if ox * vx + oy * vy < 0.0:  # would point backwards: stop
            ox, oy = 0.0, 0.0
        out[row, 0], out[row, 1] = ox, oy


@njit(cache=True)
def deliveries(xy, carrying, centres, radii2, rows_out, bases_out):
    """Robots carrying a puck whose centre is inside a base (squared distance under
    its radius squared), in row order, into `rows_out`, and the first such
    base of each into `bases_out`. Returns their count."""
    found = 0
    for row in range(xy.shape[0]):
        if not carrying[row]:
            continue
        for k in range(centres.shape[0]):
            dx, dy = xy[row, 0] - centres[k, 0], xy[row, 1] - centres[k, 1]
            if dx * dx + dy * dy < radii2[k]:
                rows_out[found], bases_out[found] = row, k
                found += 1
                break
    return found


@njit(cache=True)
def puck_reach(xy, pucks, carrying, reach2, d2, rows_out):
    """Squared distances (W, N, P) from every robot to every puck of its world into
    `d2`; the rows of the robots not carrying a puck that are within reach
    (d2 <= reach2) of one go into `rows_out`, in order. Returns their count."""
    worlds, robots, count = d2.shape
    found = 0
    for w in range(worlds):
        for i in range(robots):
            row = w * robots + i
            x, y = xy[row, 0], xy[row, 1]
            near = False
            for j in range(count):
                dx, dy = x - pucks[w, j, 0], y - pucks[w, j, 1]
                value = dx * dx + dy * dy
                d2[w, i, j] = value
                near = near or value <= reach2
            if near and not carrying[row]:
                rows_out[found] = row
                found += 1
    return found


@njit(cache=True)
def nearest_puck(d2, reach2, taken):
    """Index of the nearest puck within reach (d2 <= reach2) not `taken`, the lowest
    index on a tie; -1 if none."""
    best, nearest = np.inf, -1
    for j in range(d2.shape[0]):
        if d2[j] <= reach2 and not taken[j] and d2[j] < best:
            best, nearest = d2[j], j
    return nearest


@njit(cache=True)
def first_free(candidates, ox, oy, bounds):
    """Index of the first candidate spot (C, 2) whose squared distance to every
    obstacle (ox, oy) is at least its bound; -1 if none."""
    for c in range(candidates.shape[0]):
        x, y = candidates[c, 0], candidates[c, 1]
        free = True
        for o in range(ox.shape[0]):
            dx, dy = x - ox[o], y - oy[o]
            if not dx * dx + dy * dy >= bounds[o]:
                free = False
                break
        if free:
            return c
    return -1
