"""The robot core: a batch of B foraging robots with their collision-avoidance method.

`RobotBatch.act(observation) -> Command` runs one control tick for every
row. Rows are robots; in experiments they are flat and world-major (row
``w * N + i`` is robot i of world w), and a ROS controller is a batch of one.

Tick order, per robot (all rows at once, as arrays):

1. sense: sensors blocked by a robot within the collision radius;
2. stage bookkeeping: the running stage's collision time C ends at the first
   tick the robot is clear; an avoidance action ends ``action_time`` after
   its stage began;
3. a robot that is not executing an avoidance action and is blocked begins a
   new stage: the previous stage is closed (C, P, reward), the learner
   updated (learning on), the method asked for an action (only these rows);
4. steering: avoiding robots turn to their action's heading; the others
   forage (wander, or head for the nearest base when carrying; a wall within
   the collision radius ahead turns them back at a random angle);
5. a heading controller turns the target heading into (linear, angular),
   and the LEDs show searching (1), carrying (2) or avoiding (3).

The code below is the numpy reference; `swarm_rl.compiled` runs the same tick,
to the bit, in numba kernels (``core``: auto, compiled, python).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_contracts import fmath
from swarm_contracts.types import (
    KIND_ROBOT,
    KIND_WALL,
    LED_AVOIDING,
    LED_CARRYING,
    LED_SEARCHING,
    SENSORS,
    Command,
)

from . import compiled, persistence
from .config import RobotConfig
from .foraging import ForagingState, TickSettings
from .methods.base import StageInput, make_method
from .records import Decisions, StageCounters
from .rng import RobotStreams
from .stages import StageBook
from .states import (
    binary_states,
    extended_states,
    full_state,
    kind_states,
    robots_in_collision,
)

if LED_CARRYING != LED_SEARCHING + 1:  # _control adds `carrying` to LED_SEARCHING
    raise RuntimeError("swarm_rl.robot assumes LED carrying = searching + 1")


@dataclass(frozen=True)
class ArenaGeometry:
    """What a robot knows of the arena: its side and the home bases."""

    side: float
    """Side of the square arena, m."""
    base_centres: np.ndarray
    """(K, 2) bases' centres in the arena frame, m."""
    base_radii: np.ndarray
    """(K,) bases' radii, m."""

    def __post_init__(self) -> None:
        centres = np.asarray(self.base_centres, dtype=float).reshape(-1, 2)
        radii = np.asarray(self.base_radii, dtype=float).reshape(-1)
        if len(centres) == 0 or len(centres) != len(radii):
            raise ValueError(
                f"arena geometry: need K >= 1 base centres (K, 2) and radii (K,), got "
                f"{np.shape(self.base_centres)} and {np.shape(self.base_radii)}"
            )
        if not self.side > 0:
            raise ValueError(f"arena geometry: side must be positive, got {self.side!r}")
        object.__setattr__(self, "base_centres", centres)
        object.__setattr__(self, "base_radii", radii)

    @classmethod
    def from_arena(cls, arena: object) -> ArenaGeometry:
        """From a `sim_world.config.ArenaConfig` (or any object with its three members)."""
        return cls(float(arena.side), arena.base_centres(), arena.base_radii())


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


class RobotBatch:
    """B robots' foraging and collision avoidance, as arrays.

    Per tick: ``command = batch.act(observation)``; afterwards `decisions`
    holds the stages that began in that tick (or None). `learning` may be
    switched at any time (off: greedy, no updates). `counters()` gives each
    robot's stage statistics, `reset_counters()` restarts them;
    `learner_arrays()` exposes the learner's tables; `save` / `load` write
    and read them (`swarm_rl.persistence`).

    Args:
        config: the robot settings (method, reward, learner parameters).
        geometry: the arena's side and bases; None until it is known (a ROS
            controller learns it from the arena's announcement and sets
            `geometry` before the first `act`, which refuses to run without it).
        dt: the world's tick (``world.dt``), s: an observation of tick k is at
            k * dt. Like the geometry it is the world's, never a robot setting:
            in-process from the world's configuration, in ROS from the arena's
            announcement (None until then; `dt` is set before the first `act`).
        seeds: (B,) root seed of each row's world.
        robot_ids: (B,) each row's robot index in its world (its stream is
            ``swarm_contracts.seeding.robot_stream(seed, id)``).
        learning: learning phase (True) or frozen greedy evaluation (False).
        core: which implementation runs the tick (`swarm_rl.compiled`): "auto" (compiled,
            numpy when numba does not import), "compiled" (an error without numba) or
            "python" (the numpy reference). Every path gives the same bits.
    """

    def __init__(
        self,
        config: RobotConfig,
        geometry: ArenaGeometry | None,
        seeds: np.ndarray,
        robot_ids: np.ndarray,
        *,
        dt: float | None,
        learning: bool = True,
        core: str = "auto",
    ) -> None:
        self.config = config
        self.geometry = geometry
        self.streams = RobotStreams(seeds, robot_ids)
        self.robot_ids = self.streams.robot_ids
        self.size = len(self.robot_ids)
        if self.size == 0:
            raise ValueError("a robot batch needs at least one robot")
        self.method = make_method(config, self.size)
        self.method.bind(self.streams.seeds, self.robot_ids)
        self.learning = bool(learning)
        self.decisions: Decisions | None = None
        """The stages that began during the last `act`, or None when none did."""
        self._dt: float | None = None
        self.settings: TickSettings | None = None
        """The foraging and avoidance settings as the tick uses them (once dt is known)."""
        self._init_state()
        self.core_request = core
        """The ``core`` asked for (auto, compiled, python); `core` says which one runs."""
        if core not in compiled.CORES:
            raise ValueError(f"core must be one of {compiled.CORES}, got {core!r}")
        self._compiled = None
        self.core = "python"  # chosen (`_select_core`) once the dt is known
        self.dt = dt

    @property
    def dt(self) -> float | None:
        """The world's tick, s (None until known); setting it derives the tick counts."""
        return self._dt

    @dt.setter
    def dt(self, dt: float | None) -> None:
        if dt == self._dt:
            return
        if dt is None or not dt > 0:
            raise ValueError(f"robot batch: the world's dt must be positive, got {dt!r} s")
        self.method.set_dt(dt)  # ValueError when the method cannot run at this tick
        self._dt = float(dt)
        self.settings = TickSettings.from_config(self.config, self.method.per_sensor, self._dt)
        self.book.dt = self._dt
        self._select_core()

    def _select_core(self) -> None:
        """The implementation for the batch's method (again when `method` was replaced)."""
        self._compiled = compiled.select(self, self.core_request)
        if self._compiled is not None:
            self.streams.use_compiled()
        self.core = "python" if self._compiled is None else self._compiled.name
        """The implementation that runs `act` (`swarm_rl.compiled`): "compiled" (the whole
        tick), "hybrid" (compiled around the method's numpy stage path) or "python"."""

    @classmethod
    def for_worlds(
        cls,
        config: RobotConfig,
        geometry: ArenaGeometry,
        seeds: list[int] | np.ndarray,
        robots: int,
        *,
        dt: float,
        learning: bool = True,
        core: str = "auto",
    ) -> RobotBatch:
        """The robots of len(seeds) worlds of `robots` each, rows world-major."""
        seeds = np.asarray(seeds, dtype=np.int64)
        rows_seed = np.repeat(seeds, robots)
        rows_id = np.tile(np.arange(robots), len(seeds))
        return cls(config, geometry, rows_seed, rows_id, dt=dt, learning=learning, core=core)

    def _init_state(self) -> None:
        self.book = StageBook(self.size, self._dt, self.config.reward)
        """Each robot's stages: the running one, the previous one, the counters."""
        self.foraging = ForagingState.fresh(self.size)
        """Each robot's foraging arrays (target heading, avoidance, holds)."""
        self.runtime: dict[str, np.ndarray] = {**self.foraging.arrays(), **self.book.arrays}
        """Everything besides the learner that `save` keeps to resume a run exactly."""

    # ------------------------------------------------------------------ reporting

    def counters(self) -> StageCounters:
        """Per-robot stage statistics since the last `reset_counters` (copies)."""
        return self.book.counters()

    def reset_counters(self) -> None:
        """Start the counters afresh (e.g. when the evaluation phase begins)."""
        self.book.reset_counters()

    def learner_arrays(self) -> dict[str, np.ndarray]:
        """The learner's tables by name, arrays (B, ...) (empty for non-learning methods)."""
        return self.method.learner_arrays()

    # ------------------------------------------------------------------ persistence

    def save(self, path: str, *, runtime: bool = True) -> None:
        """Write the learner state (and, with `runtime`, everything needed to resume)."""
        persistence.save(self, path, runtime=runtime)

    def load(
        self, path: str, *, policy_only: bool = False, rows: np.ndarray | None = None
    ) -> None:
        """Read a file written by `save`; see `swarm_rl.persistence.load`."""
        persistence.load(self, path, policy_only=policy_only, rows=rows)

    # ------------------------------------------------------------------ the tick

    def check(self, obs: object) -> tuple:
        """(tick, ranges float32, kinds, pose, carrying) of `obs`, or a ValueError saying
        what does not fit this batch (shapes, or a time off its control period)."""
        b = self.size
        # the robot reads its sensors at float32 precision, as the ROS messages carry
        # them: in-process and ROS runs then see bit-identical readings
        ranges = np.asarray(obs.ranges).astype(np.float32)
        kinds = np.asarray(obs.kinds)
        pose = np.asarray(obs.pose)
        carrying = np.asarray(obs.carrying, dtype=bool)
        if ranges.shape != (b, SENSORS) or kinds.shape != (b, SENSORS):
            raise ValueError(
                f"observation: ranges {ranges.shape} and kinds {kinds.shape} must be ({b}, 8)"
            )
        for name in ("neighbour_heading", "neighbour_state"):
            if np.shape(getattr(obs, name)) != (b, SENSORS):
                raise ValueError(
                    f"observation: {name} {np.shape(getattr(obs, name))} must be ({b}, 8)"
                )
        if pose.shape != (b, 3) or carrying.shape != (b,):
            raise ValueError(
                f"observation: pose {pose.shape} must be ({b}, 3), carrying {carrying.shape} "
                f"({b},)"
            )
        tick = int(obs.tick)
        dt = self.settings.dt
        expected = tick * dt
        # the first row stands for all: a world's rows share one clock
        time = obs.time if isinstance(obs.time, float) else float(np.ravel(obs.time)[0])
        if abs(time - expected) > 1e-6 * max(1.0, expected):
            raise ValueError(
                f"observation time {obs.time} s at tick {tick} does not match the world's dt "
                f"{self._dt} s this robot batch was given"
            )
        return tick, ranges, kinds, pose, carrying

    def act(self, obs: object) -> Command:
        """One control tick: the command (B rows) answering `obs` (an `Observation`)."""
        if self.geometry is None:
            raise ValueError("robot batch: the arena geometry is not known yet (set `geometry`)")
        if self._dt is None:
            raise ValueError("robot batch: the world's dt is not known yet (set `dt`)")
        if self._compiled is not None:
            stale = self._compiled.method is not self.method  # replaced, e.g. by envs.stage
            if stale or self._compiled.geometry is not self.geometry:  # set by a ROS run
                self._select_core()
            if self._compiled is not None:
                return self._compiled.act(obs)
        tick, ranges, kinds, pose, carrying = self.check(obs)
        u = self.streams.next()
        theta = pose[:, 2]
        f, s = self.foraging, self.settings
        if not f.started[0]:
            f.target[:] = theta
            f.started[0] = True
        near = ranges <= s.radius
        block = near & (kinds == KIND_ROBOT)
        any_block = np.logical_or.reduce(block, axis=1)
        avoiding = f.avoiding  # changed in place: the state's array, never rebound
        avoiding &= tick < f.avoid_end
        if s.end_when_clear:
            avoiding &= any_block  # the action ends once no sensor is blocked
        # C ends at the first clear tick, or (collision_ends: foraging) once the robot
        # is clear and its action over
        self.book.note_clear(tick, any_block | avoiding if s.c_until_free else any_block)
        home = self._home_heading(pose)
        starts = any_block & ~avoiding
        self.decisions = None
        if np.logical_or.reduce(starts):
            rows = starts.nonzero()[0]
            self.begin_stages(rows, tick, obs, block, ranges, kinds, carrying, theta, home, u)
        self._steer(tick, near & (kinds == KIND_WALL), carrying, theta, home, u)
        return self._control(theta, carrying)

    def _home_heading(self, pose: np.ndarray) -> np.ndarray:
        """Absolute heading (B,) rad from each robot to its nearest base."""
        centres = self.geometry.base_centres
        if len(centres) == 1:
            return fmath.atan2(centres[0, 1] - pose[:, 1], centres[0, 0] - pose[:, 0])
        diff = centres[None, :, :] - pose[:, None, :2]
        nearest = (diff[:, :, 0] * diff[:, :, 0] + diff[:, :, 1] * diff[:, :, 1]).argmin(axis=1)
        d = diff[np.arange(len(diff)), nearest]
        return fmath.atan2(d[:, 1], d[:, 0])

    def _steer(self, tick, wall_near, carrying, theta, home, u) -> None:
        """Foraging target headings of the robots not executing an avoidance action.

        wall_near (B, 8): a wall within the collision radius per sensor.
        """
        f, s = self.foraging, self.settings
        free = ~f.avoiding & (tick >= f.hold_end)
        wander = free & (u[:, 0] < s.wander_p) & ~carrying
        turn = u[:, 1] * (2.0 * s.wander_turn) - s.wander_turn
        target = f.target + turn * wander
        target = np.where(free & carrying, home, target)
        # only walls ahead (sensors 7, 0, 1) turn the robot back
        wall = free & (wall_near[:, 0] | wall_near[:, 1] | wall_near[:, 7])
        if np.logical_or.reduce(wall):
            # walls never start a stage: turn back into the arena at a random angle
            back = theta + np.pi + u[:, 1] * (2.0 * s.wall_spread) - s.wall_spread
            target = np.where(wall, back, target)
            f.hold_end[wall] = tick + s.escape_ticks
        f.target[:] = _wrap(target)

    def _control(self, theta: np.ndarray, carrying: np.ndarray) -> Command:
        error = _wrap(self.foraging.target - theta)
        fc, w_max = self.config.foraging, self.settings.w_max
        angular = np.minimum(np.maximum(fc.heading_gain * error, -w_max), w_max)
        linear = (np.abs(error) <= self.settings.turn_limit) * fc.cruise_speed
        led = carrying.view(np.uint8) + np.uint8(LED_SEARCHING)  # 1, or 2 when carrying
        led[self.foraging.avoiding] = LED_AVOIDING
        return Command(linear=linear, angular=angular, led=led)

    def begin_stages(self, rows, tick, obs, block, ranges, kinds, carrying, theta, home, u):
        """Close the running stage of `rows`, learn from it, and choose their actions (the
        numpy stage path, which the hybrid compiled core calls too)."""
        cfg = self.config
        bl = block[rows]
        heading_nb = np.asarray(obs.neighbour_heading)[rows].astype(np.float32).astype(float)
        s = self.settings
        if s.kind:
            wall = (ranges[rows] <= s.radius) & (kinds[rows] == KIND_WALL)
            sensor_state = kind_states(bl, wall)
        elif s.extended:
            sensor_state = extended_states(bl, heading_nb)
        else:
            sensor_state = binary_states(bl)
        full = full_state(bl)
        book = self.book
        xy = np.asarray(obs.pose)[rows, :2] if book.tracks_progress else None
        progress = book.progress(rows, xy) if xy is not None else None
        previous = book.close(rows, tick, full, self.method, self.learning, progress)
        if xy is not None:  # the course held as the stage begins, before it is replaced
            target = self.foraging.target[rows]
            book.mark_course(rows, xy, np.where(carrying[rows], home[rows], target))
        stage_in = StageInput(rows, bl, sensor_state, full, u[rows, 2:6])
        if self.method.uses_surroundings:
            stage_in.ranges = ranges[rows]
            stage_in.kinds = kinds[rows]
            stage_in.neighbour_state = np.asarray(obs.neighbour_state)[rows]
            stage_in.carrying = carrying[rows]
            course = np.where(carrying[rows], home[rows], self.foraging.target[rows]) - theta[rows]
            stage_in.course = _wrap(course)
        choice = self.method.decide(stage_in, self.learning)
        n = robots_in_collision(bl, heading_nb)
        self.decisions = Decisions(
            tick=tick,
            time=tick * self.settings.dt,
            method=cfg.method.name,
            action_space=self.method.action_space,
            learning=self.learning,
            rows=rows,
            robot_ids=self.robot_ids[rows],
            stage=self.book.stage[rows],
            sensor_state=sensor_state,
            full_state=full,
            votes=choice.votes,
            distribution=choice.distribution,
            action=choice.action,
            robots_in_collision=n,
            **previous,
        )
        self.book.begin(rows, tick, sensor_state, full, choice, n)
        f = self.foraging
        f.avoiding[rows] = True
        f.avoid_end[rows] = tick + self.settings.action_ticks
        f.hold_end[rows] = tick
        f.target[rows] = _wrap(theta[rows] + choice.heading)
