"""The ARGoS experiment file of one foraging world, written from a `WorldConfig`.

Units: ARGoS's Krembot is a foot-bot body (radius `FOOTBOT_RADIUS`), whatever
the configuration's body radius, so the arena is built scaled by
``unit = FOOTBOT_RADIUS / config.body_radius``: every length of the world
(arena side, bases, pucks, speeds) is multiplied by it on the way in and
divided by it on the way out. With ``body_scale`` 1 the arena is built in
Krembot units (a Krembot-sized world blown up 2.6166 times around the
foot-bot body); with 2.6165 in foot-bot units (unit ~ 1, the arena as the
file gives it).

The frame is the contract's: origin at the arena's lower-left inner corner.
The robots are declared parked in rows below the south wall, outside the
arena: `reset` moves each one to its start pose, which ARGoS accepts only
where the body is free, and a parked robot is never in the way.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

from sim_world.argos.native import FOOTBOT_RADIUS
from sim_world.config import WorldConfig

__all__ = ["LED_RING", "WALL", "experiment_xml", "unit"]

WALL = 0.1
"""Wall thickness, ARGoS m (the walls are boxes outside the side x side floor)."""
LED_RING = FOOTBOT_RADIUS + 0.005
"""Radius of the Krembot's LED ring, ARGoS m (footbot_entity.cpp LED_RING_RADIUS)."""
_PARK = 2.0 * FOOTBOT_RADIUS + 0.05  # spacing of the parking spots, m


def unit(config: WorldConfig) -> float:
    """ARGoS metres per metre of the world's configuration."""
    return FOOTBOT_RADIUS / config.body_radius


def ticks_per_second(config: WorldConfig) -> int:
    """ARGoS's ticks per second for the control period ``dt`` (it must be 1 / integer)."""
    rate = 1.0 / config.dt
    if abs(rate - round(rate)) > 1e-9 or round(rate) < 1:
        raise ValueError(f"world.backend argos needs 1 / dt to be an integer (dt = {config.dt})")
    return round(rate)


def _parking(robots: int, side: float) -> tuple[list[tuple[float, float]], float]:
    columns = max(1, int((side + 2 * WALL) / _PARK))
    spots = []
    for i in range(robots):
        row, column = divmod(i, columns)
        spots.append((-WALL + _PARK / 2 + column * _PARK, -WALL - 0.2 - row * _PARK))
    lowest = spots[-1][1] if spots else -WALL
    return spots, lowest


def experiment_xml(config: WorldConfig, robots: int, library: str) -> str:
    """The experiment file's text for `robots` robots; `library` is the extension's path."""
    u = unit(config)
    side = config.arena.side * u
    spots, lowest = _parking(robots, side)
    low_y = lowest - FOOTBOT_RADIUS - 0.1
    high = side + WALL + 0.1
    low_x = -WALL - 0.1
    size_x, size_y = high - low_x, high - low_y
    bases = ";".join(
        f"{b.centre[0] * u!r},{b.centre[1] * u!r},{b.radius * u!r}" for b in config.arena.bases
    )
    lib = quoteattr(library)
    half, long = side / 2, side + 2 * WALL
    walls = [
        ("wall_south", half, -WALL / 2, long, WALL),
        ("wall_north", half, side + WALL / 2, long, WALL),
        ("wall_west", -WALL / 2, half, WALL, long),
        ("wall_east", side + WALL / 2, half, WALL, long),
    ]
    wall_xml = "\n".join(
        f'    <box id="{name}" size="{sx!r},{sy!r},0.5" movable="false">'
        f'<body position="{x!r},{y!r},0" orientation="0,0,0"/></box>'
        for name, x, y, sx, sy in walls
    )
    bots = "\n".join(
        f'    <foot-bot id="kb{i}"><body position="{x!r},{y!r},0" orientation="0,0,0"/>'
        f'<controller config="kb"/></foot-bot>'
        for i, (x, y) in enumerate(spots)
    )
    pucks = config.pucks
    return f"""<?xml version="1.0" ?>
<argos-configuration>
  <framework>
    <system threads="0"/>
    <experiment length="0" ticks_per_second="{ticks_per_second(config)}" random_seed="1"/>
  </framework>
  <controllers>
    <swarm_krembot_forager id="kb" library={lib}>
      <actuators>
        <differential_steering implementation="default"/>
        <leds implementation="default" medium="leds"/>
      </actuators>
      <sensors>
        <footbot_proximity implementation="default" show_rays="false"/>
        <footbot_light implementation="rot_z_only" show_rays="false"/>
        <footbot_imu implementation="rpy"/>
        <colored_blob_omnidirectional_camera implementation="rot_z_only" medium="leds"
                                             show_rays="false"/>
      </sensors>
      <params half_width_deg="{config.sensor.half_width_deg!r}"/>
    </swarm_krembot_forager>
  </controllers>
  <loop_functions library={lib} label="swarm_foraging">
    <foraging side="{side!r}" bases="{bases}" puck_radius="{pucks.radius * u!r}"
              pickup_radius="{pucks.pickup_radius * u!r}" body_radius="{FOOTBOT_RADIUS!r}"
              led_ring="{LED_RING!r}" spawn_attempts="{pucks.spawn_attempts}"/>
  </loop_functions>
  <arena size="{size_x!r},{size_y!r},1" center="{low_x + size_x / 2!r},{low_y + size_y / 2!r},0.5">
{wall_xml}
{bots}
  </arena>
  <physics_engines>
    <dynamics2d id="dyn2d" iterations="{config.physics.substeps}"/>
  </physics_engines>
  <media>
    <led id="leds"/>
  </media>
</argos-configuration>
"""


def check_supported(config: WorldConfig) -> None:
    """Raise ValueError for settings the plugin's sensors cannot give."""
    ticks_per_second(config)
    if config.sensor.range_max >= 0.2551 * config.robot.radius / 0.0325:
        raise ValueError(
            f"world.backend argos: sensor.range_max {config.sensor.range_max} m must be below "
            "the plugin's proximity ray (0.2551 m at the Krembot's size)"
        )
    if not math.isfinite(unit(config)):
        raise ValueError("world.backend argos: the body radius must be positive")
