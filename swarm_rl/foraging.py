"""The foraging tick's settings and state: what every path of `RobotBatch.act` reads and writes.

`TickSettings` is the robot configuration as the tick uses it (ticks, radians,
flags), derived once; `ForagingState` holds each robot's foraging arrays,
changed in place by the numpy path (`swarm_rl.robot`) and the compiled one
(`swarm_rl.compiled`, which hands `ForagingState.kernel_arrays` to
`swarm_rl.kernels`), so that both see, save and resume one state.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from . import encodings as enc
from .config import RobotConfig


@dataclass(frozen=True)
class TickSettings:
    """The foraging and avoidance settings in the units the tick uses."""

    dt: float
    """The world's tick, s (``world.dt``: from the world's configuration or the arena's
    announcement, never a robot setting)."""
    radius: float
    """The collision radius, m: a robot this close starts a stage, a wall a turn."""
    action_ticks: int
    """Ticks an avoidance action runs at most (``avoidance.action_time``, >= 1)."""
    escape_ticks: int
    """Ticks a wall-escape heading is held (``foraging.wall_escape_time``, >= 1)."""
    end_when_clear: bool
    """``avoidance.end: clear``: an action ends at the first tick no sensor is blocked."""
    c_until_free: bool
    """``avoidance.collision_ends: foraging``: C lasts while the action runs."""
    extended: bool
    """The per-sensor states are extended (a per-sensor method with ``method.state:
    extended``)."""
    kind: bool
    """The per-sensor states tell a robot from a wall (``method.state: kind``, beyond the
    paper: docs/model.md)."""
    turn_limit: float
    """Heading error above which the robot turns in place, rad."""
    wander_p: float
    """Per tick, the chance of a new random-walk heading."""
    wander_turn: float
    """The random walk's largest turn, rad."""
    wall_spread: float
    """Turning back from a wall: 180 deg + uniform within +- this, rad."""
    w_max: float
    """The largest angular speed commanded, rad/s."""

    @classmethod
    def from_config(cls, config: RobotConfig, per_sensor: bool, dt: float) -> TickSettings:
        """The settings of `config` at the world's tick `dt` (s) for a method with
        (`per_sensor`) or without per-sensor learners."""
        fc, av = config.foraging, config.avoidance
        state = enc.STATE.code(config.method.state)
        return cls(
            dt=dt,
            radius=fc.collision_radius,
            action_ticks=max(1, round(av.action_time / dt)),
            escape_ticks=max(1, round(fc.wall_escape_time / dt)),
            end_when_clear=enc.AVOIDANCE_END.code(av.end) == enc.END_CLEAR,
            c_until_free=enc.COLLISION_ENDS.code(av.collision_ends) == enc.C_ENDS_FORAGING,
            extended=per_sensor and state == enc.STATE_EXTENDED,
            kind=per_sensor and state == enc.STATE_KIND,
            turn_limit=np.radians(fc.turn_in_place_deg),
            wander_p=fc.wander_turn_probability,
            wander_turn=np.radians(fc.wander_max_turn_deg),
            wall_spread=np.radians(fc.wall_spread_deg),
            w_max=fc.max_angular_speed,
        )


@dataclass(frozen=True)
class ForagingState:
    """Each robot's foraging arrays (B rows), changed in place (never rebound)."""

    started: np.ndarray
    """(1,) bool: the first tick has set every target heading."""
    target: np.ndarray
    """(B,) the target heading, rad."""
    avoiding: np.ndarray
    """(B,) bool: an avoidance action runs."""
    avoid_end: np.ndarray
    """(B,) int64: the tick the running action ends at the latest."""
    hold_end: np.ndarray
    """(B,) int64: the tick until which the heading is held (a stage's start, a wall turn)."""

    @classmethod
    def fresh(cls, robots: int) -> ForagingState:
        """The state before the first tick."""
        return cls(
            started=np.zeros(1, dtype=bool),
            target=np.zeros(robots),
            avoiding=np.zeros(robots, dtype=bool),
            avoid_end=np.zeros(robots, dtype=np.int64),
            hold_end=np.full(robots, -1, dtype=np.int64),
        )

    def arrays(self) -> dict[str, np.ndarray]:
        """The arrays by name (saved as runtime state), in field order."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def kernel_arrays(self) -> tuple[np.ndarray, ...]:
        """The arrays in the kernels' order: (started, target, avoiding, avoid_end,
        hold_end); the arrays themselves (`dataclasses.astuple` would copy them)."""
        return tuple(getattr(self, f.name) for f in fields(self))
