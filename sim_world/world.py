"""The foraging world: `WorldBatch` steps several independent worlds; `World` is one.

Tick order (one `step`), the same for every world:

1. Commands are checked and clamped: linear speed to +-robot.max_linear,
   turn rate to +-robot.max_turn_rate_deg; the LED states are stored.
2. Physics: each robot's velocity is set to its command, along its heading
   at mid-tick (theta + w dt / 2), less its part into bodies it touches
   (robots do not push, unless physics.push; `WorldBatch._hold_back`); the space takes
   physics.substeps steps.
3. Deliveries: a robot carrying a puck whose centre is inside a base drops
   it there; that base's count goes up by one (the first base in the
   configuration's order if bases overlap).
4. Pickups: a robot not carrying a puck whose centre is within
   pucks.pickup_radius of a puck's centre picks up the nearest such puck;
   when two robots reach one puck, the lower row gets it. Each picked-up
   puck is replaced at once by a new one at a uniformly random free spot
   (`placement.free_puck_spot`), in row order, so the number of pucks on the
   floor never changes.
5. Sensing of the new poses (with this tick's LED states); the observation
   is returned with this tick's events.

`reset` places the robots first (seeded, non-overlapping), then the pucks,
both from the world's stream `seeding.world_rng(seed)`, and builds a fresh
pymunk Space: a world's run depends only on its seed and its commands.
"""

from __future__ import annotations

import operator
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from copy import deepcopy
from typing import Any

import numpy as np

from sim_world.config import WorldConfig
from sim_world.kernels import (
    clamp_commands,
    deliveries,
    hold_back,
    nearest_puck,
    puck_reach,
    sincos,
)
from sim_world.one_world import OneWorld
from sim_world.physics import SPARE_ROWS, ArenaSpace
from sim_world.placement import (
    check_fits,
    free_puck_spot,
    free_spot_among,
    reset_option,
    start_poses,
)
from sim_world.sensing import SensorModel, wrap_angle
from swarm_contracts.seeding import world_rng
from swarm_contracts.types import Command, Event, Events, Observation

__all__ = ["World", "WorldBatch"]

_MAX_LED = 3


class WorldBatch:
    """`worlds` independent worlds of `robots` robots each, sensed in one pass.

    Arrays are flat and world-major: row ``w * robots + i`` is robot i of world w.
    """

    def __init__(self, config: WorldConfig, robots: int, worlds: int) -> None:
        if not isinstance(robots, int) or isinstance(robots, bool) or robots < 1:
            raise ValueError(f"robots must be a positive integer (got {robots!r})")
        if not isinstance(worlds, int) or isinstance(worlds, bool) or worlds < 1:
            raise ValueError(f"worlds must be a positive integer (got {worlds!r})")
        check_fits(config, robots)  # before allocating work arrays for that many
        self.config, self.robots, self.worlds = config, robots, worlds
        self.rows = robots * worlds
        sensor, scale = config.sensor, config.body_scale
        self._sensor = SensorModel(
            worlds,
            robots,
            config.arena.side,
            config.body_radius,
            sensor.range_max * scale,  # physical reach; readings come back / scale
            sensor.half_width,
            sensor.range_min * scale,
            sensor.clamp_below_min,
            config.physics.collision_slop,
            sensor.model,
            scale,
            -config.physics.push_depth if config.physics.push else None,
        )
        self._pickup2 = config.pucks.pickup_radius**2
        self._max_linear = config.robot.max_linear
        self._max_angular = config.robot.max_angular
        self._centres = config.arena.base_centres()
        self._radii2 = config.arena.base_radii() ** 2
        self._arenas: list[ArenaSpace] = []
        self.tick = -1
        threads = min(config.physics.threads, worlds)
        self._pool = ThreadPoolExecutor(threads) if threads > 1 else None
        self._chunks = [range(t, worlds, threads) for t in range(threads)]

    # -- state the arena node and the renderer may read --------------------------
    @property
    def pose(self) -> np.ndarray:
        """(B, 3) x, y (m), theta (rad, in (-pi, pi]) of every robot (a copy)."""
        self._require_reset()
        return self._pose(wrap_angle(self._theta))

    def _pose(self, theta: np.ndarray) -> np.ndarray:
        pose = np.empty((self.rows, 3))
        pose[:, :2] = self._xy
        pose[:, 2] = theta
        return pose

    @property
    def carrying(self) -> np.ndarray:
        """(B,) bool: the robot carries a puck (a copy)."""
        self._require_reset()
        return self._carrying.copy()

    @property
    def pucks(self) -> np.ndarray:
        """(worlds, pucks.count, 2) centres of the pucks on the floor, m (a copy)."""
        self._require_reset()
        return self._pucks.copy()

    @property
    def delivered(self) -> np.ndarray:
        """(worlds, bases) pucks delivered to each base since reset."""
        self._require_reset()
        return self._delivered.copy()

    @property
    def led(self) -> np.ndarray:
        """(B,) uint8 LED states from the last command (0 after reset)."""
        self._require_reset()
        return self._led.copy()

    def _require_reset(self) -> None:
        if self.tick < 0:
            raise RuntimeError("call reset(seed=...) before using the world")

    # -- the gym-shaped API --------------------------------------------------------
    def reset(
        self, *, seeds: Sequence[int], options: Mapping[str, Any] | None = None
    ) -> tuple[Observation, dict[str, Any]]:
        """Start every world afresh; world w from root seed ``seeds[w]``.

        `options` (optional, for scripted scenarios) may give ``"poses"``, (B, 3)
        x, y, theta to start from instead of random poses, and ``"pucks"``,
        (worlds, pucks.count, 2) puck centres instead of random ones.
        Returns the tick-0 observation and an info dict (``seeds``).
        """
        seeds = [operator.index(s) for s in seeds]
        if len(seeds) != self.worlds:
            raise ValueError(f"reset needs {self.worlds} seeds, got {len(seeds)}")
        if any(s < 0 for s in seeds):
            raise ValueError(f"seeds must be non-negative integers (got {seeds})")
        options = dict(options or {})
        unknown = set(options) - {"poses", "pucks"}
        if unknown:
            raise ValueError(f"unknown reset options: {sorted(unknown)} (known: poses, pucks)")
        cfg, n = self.config, self.robots
        given_poses = self._given(options.get("poses"), (self.rows, 3), "poses")
        given_pucks = self._given(options.get("pucks"), (self.worlds, cfg.pucks.count, 2), "pucks")
        self._rngs = [world_rng(s) for s in seeds]
        poses = np.empty((self.rows, 3))
        self._pucks = np.empty((self.worlds, cfg.pucks.count, 2))
        self._arenas = []
        # all worlds' drive records and poses: one assignment fills, one slice reads all
        self._drives = np.zeros((self.worlds, n + 1, 3))
        self._poses = np.zeros((self.worlds, n + 1 + SPARE_ROWS, 3))
        for w, rng in enumerate(self._rngs):
            rows = slice(w * n, (w + 1) * n)
            poses[rows] = start_poses(cfg, n, rng) if given_poses is None else given_poses[rows]
            if given_pucks is not None:
                self._pucks[w] = given_pucks[w]
            else:
                for j in range(cfg.pucks.count):
                    spot = free_puck_spot(cfg, rng, self._pucks[w, :j], poses[rows, :2])
                    self._pucks[w, j] = spot
            self._arenas.append(ArenaSpace(cfg, poses[rows], self._drives[w], self._poses[w]))
        self._xy = poses[:, :2].copy()
        self._theta = poses[:, 2].copy()
        self._carrying = np.zeros(self.rows, dtype=bool)
        self._led = np.zeros(self.rows, dtype=np.uint8)
        self._delivered = np.zeros((self.worlds, len(cfg.arena.bases)), dtype=np.int64)
        self._puck_d2 = np.empty((self.worlds, n, cfg.pucks.count))
        self._reaching = np.empty(self.rows, dtype=np.int64)  # rows found by a kernel
        self._bases_reached = np.empty(self.rows, dtype=np.int64)
        self.tick = 0
        return self._observe(), {"seeds": seeds}

    def clone(self, worlds: Sequence[int] | None = None) -> WorldBatch:
        """An independent copy of worlds `worlds` (default: all), as they are now.

        Each world's physics is copied whole (`ArenaSpace.clone`), with its random
        stream, pucks, carried pucks, LEDs and counts. Two copies of one state driven
        by the same commands continue bit-identically to each other, but not to the
        original: a copy's contact tree is rebuilt, so Chipmunk solves contacts in
        another order (36 robots of arena1 in a random walk, seed 0: up to 0.62 m,
        0.11 m on average, apart from the original after 1,200 ticks; the copies
        equal). Compare copies with copies (as the experiment protocol does). The
        copy's worlds are numbered 0..k-1 in the order given; `observe()` gives its
        current observation.
        """
        self._require_reset()
        every = range(self.worlds)
        chosen = list(every) if worlds is None else [operator.index(w) for w in worlds]
        n, k = self.robots, len(chosen)
        copy = WorldBatch(self.config, n, k)
        rows = (np.asarray(chosen, dtype=np.int64)[:, None] * n + np.arange(n)).reshape(-1)
        copy._rngs = [deepcopy(self._rngs[w]) for w in chosen]
        copy._drives = np.zeros((k, n + 1, 3))
        copy._poses = np.zeros((k, n + 1 + SPARE_ROWS, 3))
        copy._arenas = [
            self._arenas[w].clone(copy._drives[i], copy._poses[i]) for i, w in enumerate(chosen)
        ]
        copy._xy, copy._theta = self._xy[rows].copy(), self._theta[rows].copy()
        copy._carrying, copy._led = self._carrying[rows].copy(), self._led[rows].copy()
        copy._pucks, copy._delivered = self._pucks[chosen].copy(), self._delivered[chosen].copy()
        copy._puck_d2 = np.empty((k, n, self.config.pucks.count))
        copy._reaching = np.empty(copy.rows, dtype=np.int64)
        copy._bases_reached = np.empty(copy.rows, dtype=np.int64)
        copy.tick = self.tick
        copy._observe()  # the contacts that hold the next commands back
        return copy

    def observe(self) -> Observation:
        """The observation of the current state (the one the last `reset`/`step` returned)."""
        self._require_reset()
        return self._observe()

    def _given(self, value: Any, shape: tuple[int, ...], name: str) -> np.ndarray | None:
        return reset_option(self.config, value, shape, name)

    def step(self, commands: Command) -> tuple[Observation, Events]:
        """Advance every world one tick (order: module docstring); see `Command`."""
        self._require_reset()
        linear, angular, led = self._check(commands)
        self._drive(linear, angular)
        self.tick += 1
        events = Events(
            picked_up=np.zeros(self.rows, dtype=bool),
            delivered=np.zeros(self.rows, dtype=bool),
            delivered_base=np.full(self.rows, -1, dtype=np.int64),
        )
        self._led = led
        self._deliver(events)
        self._pick_up(events)
        return self._observe(), events

    # -- the tick's parts -------------------------------------------------------------
    def _check(self, commands: Command) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        linear, angular, led = commands.linear, commands.angular, commands.led
        arrays = (type(linear), type(angular), type(led)) == (np.ndarray,) * 3
        common = (
            arrays and linear.dtype == np.float64 and angular.dtype == np.float64
            and led.dtype == np.uint8
            and linear.shape == angular.shape == led.shape == (self.rows,)
        )  # fmt: skip
        if common:  # what RobotBatch and the ROS arena hand in: one compiled pass
            out_linear, out_angular = np.empty(self.rows), np.empty(self.rows)
            problem = clamp_commands(linear, angular, led, self._max_linear, self._max_angular,
                                     _MAX_LED, out_linear, out_angular)  # fmt: skip
            if problem == 0:
                return out_linear, out_angular, led.copy()
        return self._check_any(commands)  # other types, or a problem to name

    def _check_any(self, commands: Command) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        values = []
        for name in ("linear", "angular", "led"):
            value = np.asarray(getattr(commands, name))
            if value.shape != (self.rows,):
                raise ValueError(
                    f"Command.{name} must have shape ({self.rows},), got {value.shape}"
                )
            # A finite sum means finite entries (the full check runs only if not).
            if name != "led" and not np.isfinite(value.sum()) and not np.isfinite(value).all():
                raise ValueError(f"Command.{name} has non-finite values")
            values.append(value)
        linear, angular, led = values
        kind = led.dtype.kind
        if kind not in "ui" or led.max() > _MAX_LED or (kind == "i" and led.min() < 0):
            raise ValueError(f"Command.led must be integers 0..{_MAX_LED}")
        linear = np.maximum(linear, -self._max_linear)
        np.minimum(linear, self._max_linear, out=linear)
        angular = np.maximum(angular, -self._max_angular)
        np.minimum(angular, self._max_angular, out=angular)
        return linear, angular, led.astype(np.uint8)

    def _drive(self, linear: np.ndarray, angular: np.ndarray) -> None:
        heading = self._theta + angular * (0.5 * self.config.dt)
        velocity = np.empty((self.rows, 2))
        sin, cos = sincos(heading)  # swarm_contracts.fmath's, compiled: the same bits on every CPU
        np.multiply(linear, cos, out=velocity[:, 0])
        np.multiply(linear, sin, out=velocity[:, 1])
        velocity = self._hold_back(velocity)
        n = self.robots
        self._drives[:, :n, :2] = velocity.reshape(self.worlds, n, 2)
        self._drives[:, :n, 2] = angular.reshape(self.worlds, n)
        if self._pool is None:
            for arena in self._arenas:
                arena.advance()
        else:  # Chipmunk runs without the GIL: worlds in threads overlap
            list(self._pool.map(self._step_worlds, self._chunks))
        state = self._poses[:, :n]  # theta, x, y
        # fresh contiguous arrays (copies: the physics overwrites its poses)
        self._theta = np.ascontiguousarray(state[:, :, 0].reshape(self.rows))
        self._xy = np.ascontiguousarray(state[:, :, 1:].reshape(self.rows, 2))

    def _step_worlds(self, worlds: Sequence[int]) -> None:
        for w in worlds:
            self._arenas[w].advance()

    def _hold_back(self, velocity: np.ndarray) -> np.ndarray:
        """(B, 2) commanded velocities less their parts into bodies already touched.

        Robots do not push each other or the walls: without this, each tick's
        command would drive a robot back into a contact the solver had just
        stopped it at, and crowds would compress far beyond the overlap
        tolerance. Contacts come from the last sensing pass, in row order,
        so the sums are deterministic. A robot held back by several contacts
        at once whose corrected velocity would point backwards stops instead.
        With physics.push, robots count as touching only once they overlap by
        more than physics.push_depth, so they push each other until then.
        """
        contacts, walls = self._sensed.contacts, self._sensed.walls
        out = np.empty_like(velocity)
        normals = contacts.normals.view(float).reshape(-1, 2)
        hold_back(velocity, contacts.rows, normals, walls, out)
        return out

    def _deliver(self, events: Events) -> None:
        rows, bases = self._reaching, self._bases_reached
        found = deliveries(self._xy, self._carrying, self._centres, self._radii2, rows, bases)
        for row, base in zip(rows[:found].tolist(), bases[:found].tolist(), strict=True):
            self._carrying[row] = False
            events.delivered[row] = True
            events.delivered_base[row] = base
            self._delivered[row // self.robots, base] += 1
            x, y = self._xy[row]
            events.records.append(Event("delivery", self.tick, row, float(x), float(y), base))

    def _pick_up(self, events: Events) -> None:
        if self.config.pucks.count == 0:
            return
        d2, rows = self._puck_d2, self._reaching  # (W, N, P), (B,)
        found = puck_reach(self._xy, self._pucks, self._carrying, self._pickup2, d2, rows)
        if not found:
            return
        # d2 was computed before this tick's respawns: a puck that another robot
        # of the world took (and that was moved) must not be taken again
        taken = np.zeros((self.worlds, self.config.pucks.count), dtype=bool)
        for row in rows[:found].tolist():
            w, i = divmod(row, self.robots)
            j = nearest_puck(d2[w, i], self._pickup2, taken[w])
            if j >= 0:
                taken[w, j] = True
                self._take(w, row, j, events)

    def _take(self, w: int, row: int, j: int, events: Events) -> None:
        x, y = self._pucks[w, j]
        self._carrying[row] = True
        events.picked_up[row] = True
        events.records.append(Event("pickup", self.tick, row, float(x), float(y), -1))
        pucks, robots = self._pucks[w], self._xy[w * self.robots : (w + 1) * self.robots]
        self._pucks[w, j] = free_spot_among(
            self.config, self._rngs[w], pucks[:j], pucks[j + 1 :], robots
        )

    def _observe(self) -> Observation:
        theta = wrap_angle(self._theta)
        sensed = self._sensor.sense(self._xy, theta, self._led)
        self._sensed = sensed  # its contacts hold the next tick's commands back
        return Observation(
            tick=self.tick,
            time=self.tick * self.config.dt,
            ranges=sensed.ranges,
            kinds=sensed.kinds,
            neighbour_heading=sensed.neighbour_heading,
            neighbour_state=sensed.neighbour_state,
            pose=self._pose(theta),
            carrying=self._carrying.copy(),
        )


class World(OneWorld):
    """One foraging world of `robots` robots: a `WorldBatch` of one world.

    `reset(seed=s)` gives exactly the run of world w in a batch reset with
    ``seeds[w] == s``.
    """

    def __init__(self, config: WorldConfig, robots: int) -> None:
        self._batch = WorldBatch(config, robots, 1)
        self.config, self.robots = config, robots
