"""The arena as a `visualization_msgs/MarkerArray` for RViz or Foxglove.

Frame ``arena`` (origin at the lower-left corner, z up). Walls are one line
strip, bases flat discs, pucks small discs, robots cylinders coloured by
their LED state with an arrow for the heading. Each namespace keeps fixed
marker ids, so a viewer replaces markers in place.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from swarm_contracts.ros.stamps import stamp

FRAME = "arena"
LED_COLOURS = (  # off, searching, carrying, avoiding
    (0.5, 0.5, 0.5),
    (0.2, 0.4, 1.0),
    (0.1, 0.8, 0.2),
    (1.0, 0.3, 0.1),
)


def _marker(kind: int, ns: str, ident: int, time: float, rgb: tuple[float, ...]) -> Marker:
    marker = Marker()
    marker.header.frame_id = FRAME
    marker.header.stamp = stamp(time)
    marker.ns, marker.id, marker.type = ns, ident, kind
    marker.action = Marker.ADD
    marker.pose.orientation.w = 1.0
    marker.color = ColorRGBA(r=rgb[0], g=rgb[1], b=rgb[2], a=1.0)
    return marker


def _disc(ns: str, ident: int, time: float, xy: Any, radius: float, height: float, rgb) -> Marker:
    marker = _marker(Marker.CYLINDER, ns, ident, time, rgb)
    marker.pose.position.x, marker.pose.position.y = float(xy[0]), float(xy[1])
    marker.pose.position.z = height / 2
    marker.scale.x = marker.scale.y = 2 * radius
    marker.scale.z = height
    return marker


class ArenaMarkers:
    """The arena's MarkerArray, built once and updated in place every time it is sent.

    `config` is the world's `WorldConfig`, `robots` N. Walls and bases never
    change; robots, headings and pucks get new positions in `update`.
    """

    def __init__(self, config: Any, robots: int) -> None:
        self.config = config
        side = config.arena.side
        self.msg = MarkerArray()
        walls = _marker(Marker.LINE_STRIP, "walls", 0, 0.0, (0.9, 0.9, 0.9))
        walls.scale.x = 0.01
        corners = ((0, 0), (side, 0), (side, side), (0, side), (0, 0))
        walls.points = [Point(x=float(x), y=float(y)) for x, y in corners]
        bases = [
            _disc("bases", i, 0.0, b.centre, b.radius, 0.002, (1, 0.85, 0.2))
            for i, b in enumerate(config.arena.bases)
        ]
        radius = config.robot.radius
        self.robots = [_disc("robots", i, 0.0, (0, 0), radius, 0.05, LED_COLOURS[0])
                       for i in range(robots)]  # fmt: skip
        self.headings = []
        for i in range(robots):
            arrow = _marker(Marker.ARROW, "headings", i, 0.0, (1, 1, 1))
            arrow.scale.x, arrow.scale.y, arrow.scale.z = 0.008, 0.016, 0.02
            arrow.points = [Point(z=0.06), Point(z=0.06)]
            self.headings.append(arrow)
        self.pucks = [
            _disc("pucks", i, 0.0, (0, 0), config.pucks.radius, 0.01, (0.9, 0.2, 0.8))
            for i in range(config.pucks.count)
        ]
        self.msg.markers = [walls, *bases, *self.pucks, *self.robots, *self.headings]
        self.colours = [ColorRGBA(r=r, g=g, b=b, a=1.0) for r, g, b in LED_COLOURS]

    def update(
        self, time: float, pose: np.ndarray, led: np.ndarray, pucks: np.ndarray | None
    ) -> MarkerArray:
        """The markers at simulated `time` (s): robots at `pose (N, 3)` with LED states
        `led (N,)`, pucks at `pucks (M, 2)` (None: unchanged). Returns the shared message."""
        now = stamp(time)
        for marker in self.msg.markers:
            marker.header.stamp = now
        radius = self.config.robot.radius
        for i, (x, y, theta) in enumerate(np.asarray(pose, dtype=float).tolist()):
            body = self.robots[i]
            body.pose.position.x, body.pose.position.y = x, y
            state = int(led[i])
            body.color = self.colours[state if state < len(self.colours) else 0]
            tail, tip = self.headings[i].points
            tail.x, tail.y = x, y
            tip.x, tip.y = x + 1.5 * radius * math.cos(theta), y + 1.5 * radius * math.sin(theta)
        if pucks is not None:
            for marker, (x, y) in zip(self.pucks, np.asarray(pucks).tolist(), strict=False):
                marker.pose.position.x, marker.pose.position.y = x, y
        return self.msg
