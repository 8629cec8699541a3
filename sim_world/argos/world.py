"""`ArgosWorld` and `ArgosWorldBatch`: the World contract over ARGoS3 with the Krembot plugin.

The same API, fields, units, dtypes and shapes as `sim_world.World` and
`sim_world.WorldBatch` (docs/architecture.md, "World core API"); the physics,
the sensors and the foraging task run in ARGoS (sim_world/argos/native/).

Tick order (one `step`), ARGoS's own (``CSpace::Update``): the commands are
checked and clamped as the pymunk world does and handed to each robot's
Krembot controller; ARGoS's act phase sets the wheel speeds and LED
colours; dynamics2d takes ``physics.substeps`` steps; the loop functions
deliver (a carried puck whose robot's centre is in a base), then pick up
(row order; a picked-up puck respawns at once at a uniform free spot drawn
from ARGoS's random stream); the sensors read the new poses with this
tick's LEDs.

Readings (docs/model.md, "The argos backend"): ``ranges`` from each Krembot
proximity ray, reported like a Krembot's (divided by the unit and by
``body_scale``), ``inf`` past ``sensor.range_max``; a ray that hits reads
kind robot when the camera sees an LED blob in that sensor's wedge, else
wall; ``neighbour_state`` from the blob's colour; ``neighbour_heading`` from
the entity whose LED ring the blob lies on.

`reset(seed=s)` draws the start poses and the first pucks from the world's
stream ``seeding.world_rng(s)`` exactly as the pymunk world does, then a
32-bit seed for ARGoS's random stream (respawns) from the same stream: one
seed, one run. ARGoS runs single-threaded.
"""

from __future__ import annotations

import contextlib
import math
import operator
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from sim_world.argos import native
from sim_world.argos.engine import LocalBusyError, LocalEngine, State, WorkerEngine
from sim_world.argos.experiment import check_supported, experiment_xml, unit
from sim_world.config import WorldConfig
from sim_world.one_world import OneWorld
from sim_world.placement import check_fits, free_puck_spot, reset_option, start_poses
from swarm_contracts.seeding import world_rng
from swarm_contracts.types import (
    KIND_NONE,
    KIND_ROBOT,
    KIND_WALL,
    Command,
    Event,
    Events,
    Observation,
)

__all__ = ["ArgosWorld", "ArgosWorldBatch"]

_MAX_LED = 3


def _wrap(angle: np.ndarray) -> np.ndarray:
    return math.pi - np.mod(math.pi - angle, 2.0 * math.pi)  # into (-pi, pi]


class ArgosWorldBatch:
    """`worlds` independent ARGoS worlds of `robots` robots, rows world-major.

    `local`: run a single world in this process (True), in a worker process
    (False), or in this process when its ARGoS is free or runs the same
    experiment, else in a worker (None, the default). Batches of several
    worlds always use one worker process per world.
    """

    def __init__(
        self, config: WorldConfig, robots: int, worlds: int, *, local: bool | None = None
    ) -> None:
        if not isinstance(robots, int) or isinstance(robots, bool) or robots < 1:
            raise ValueError(f"robots must be a positive integer (got {robots!r})")
        if not isinstance(worlds, int) or isinstance(worlds, bool) or worlds < 1:
            raise ValueError(f"worlds must be a positive integer (got {worlds!r})")
        check_fits(config, robots)
        check_supported(config)
        self.config, self.robots, self.worlds = config, robots, worlds
        self.rows = robots * worlds
        self._unit = unit(config)
        self._read = 1.0 / (self._unit * config.body_scale)  # ARGoS m -> Krembot-like readings
        self._max_linear = config.robot.max_linear
        self._max_angular = config.robot.max_angular
        library = native.library_path()
        xml = experiment_xml(config, robots, str(library) if library else "")
        self._engines = [self._engine(xml, worlds, local) for _ in range(worlds)]
        self.tick = -1
        self._history: list[Command] = []

    @staticmethod
    def _engine(xml: str, worlds: int, local: bool | None) -> LocalEngine | WorkerEngine:
        if worlds == 1 and local is not False:
            try:
                return LocalEngine(xml)
            except LocalBusyError:
                if local:
                    raise
        return WorkerEngine(xml)

    def close(self) -> None:
        """Stop the worker processes (a closed batch cannot be used again)."""
        for engine in self._engines:
            engine.close()
        self._engines = []

    def __del__(self) -> None:
        for engine in getattr(self, "_engines", []):
            with contextlib.suppress(Exception):  # at interpreter shutdown
                engine.close()

    # -- state the arena node and the renderer may read --------------------------
    def _require_reset(self) -> None:
        if self.tick < 0:
            raise RuntimeError("call reset(seed=...) before using the world")

    @property
    def pose(self) -> np.ndarray:
        """(B, 3) x, y (m), theta (rad, in (-pi, pi]) of every robot (a copy)."""
        self._require_reset()
        return self._pose.copy()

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

    # -- the gym-shaped API --------------------------------------------------------
    def reset(
        self, *, seeds: Sequence[int], options: Mapping[str, Any] | None = None
    ) -> tuple[Observation, dict[str, Any]]:
        """Start every world afresh; world w from root seed ``seeds[w]``.

        `options` as in `sim_world.WorldBatch.reset` (``"poses"``, ``"pucks"``).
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
        cfg, n, u = self.config, self.robots, self._unit
        given_poses = self._given(options.get("poses"), (self.rows, 3), "poses")
        given_pucks = self._given(options.get("pucks"), (self.worlds, cfg.pucks.count, 2), "pucks")
        states = []
        for w, seed in enumerate(seeds):
            rng = world_rng(seed)
            rows = slice(w * n, (w + 1) * n)
            poses = start_poses(cfg, n, rng) if given_poses is None else given_poses[rows]
            pucks = np.empty((cfg.pucks.count, 2))
            if given_pucks is not None:
                pucks[:] = given_pucks[w]
            else:
                for j in range(cfg.pucks.count):
                    pucks[j] = free_puck_spot(cfg, rng, pucks[:j], poses[:, :2])
            argos_seed = int(rng.integers(1, 2**32 - 1))
            scaled = poses.copy()
            scaled[:, :2] *= u
            states.append(self._engines[w].reset(argos_seed, scaled, pucks * u))
        self._led = np.zeros(self.rows, dtype=np.uint8)
        self.tick = 0
        self._seeds, self._options, self._history = seeds, options, []
        observation, _ = self._absorb(states)
        return observation, {"seeds": seeds}

    def _given(self, value: Any, shape: tuple[int, ...], name: str) -> np.ndarray | None:
        return reset_option(self.config, value, shape, name)

    def step(self, commands: Command) -> tuple[Observation, Events]:
        """Advance every world one tick (order: module docstring); see `Command`."""
        self._require_reset()
        linear, angular, led = self._check(commands)
        n, u = self.robots, self._unit
        for w, engine in enumerate(self._engines):
            rows = slice(w * n, (w + 1) * n)
            engine.send_step(linear[rows] * u, angular[rows], led[rows])
        states = [engine.receive() for engine in self._engines]
        self.tick += 1
        self._led = led
        self._history.append(Command(linear, angular, led))
        return self._absorb(states)

    def observe(self) -> Observation:
        """The observation of the current state (the one the last `reset`/`step` returned)."""
        self._require_reset()
        return self._observation(copy=True)

    def clone(self, worlds: Sequence[int] | None = None) -> ArgosWorldBatch:
        """An independent copy of worlds `worlds` (default: all), as they are now.

        ARGoS cannot copy a running simulation, so the copy replays the worlds'
        runs: the same seeds and options, then every command since reset, in new
        worker processes. One seed gives one ARGoS run, so the copy is where
        the original is and, driven by the same commands, continues as it does.
        """
        self._require_reset()
        every = range(self.worlds)
        chosen = list(every) if worlds is None else [operator.index(w) for w in worlds]
        n = self.robots
        rows = (np.asarray(chosen, dtype=np.int64)[:, None] * n + np.arange(n)).reshape(-1)
        copy = ArgosWorldBatch(self.config, n, len(chosen), local=False)
        options: dict[str, Any] = {}
        if "poses" in self._options:
            options["poses"] = np.asarray(self._options["poses"], dtype=float)[rows]
        if "pucks" in self._options:
            options["pucks"] = np.asarray(self._options["pucks"], dtype=float)[chosen]
        copy.reset(seeds=[self._seeds[w] for w in chosen], options=options)
        for command in self._history:
            copy.step(Command(command.linear[rows], command.angular[rows], command.led[rows]))
        return copy

    # -- conversions from ARGoS ----------------------------------------------------
    def _check(self, commands: Command) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        values = []
        for name in ("linear", "angular", "led"):
            value = np.asarray(getattr(commands, name))
            if value.shape != (self.rows,):
                raise ValueError(
                    f"Command.{name} must have shape ({self.rows},), got {value.shape}"
                )
            if name != "led" and not np.isfinite(value).all():
                raise ValueError(f"Command.{name} has non-finite values")
            values.append(value)
        linear, angular, led = values
        kind = led.dtype.kind
        if kind not in "ui" or led.max() > _MAX_LED or (kind == "i" and led.min() < 0):
            raise ValueError(f"Command.led must be integers 0..{_MAX_LED}")
        linear = np.clip(linear.astype(float), -self._max_linear, self._max_linear)
        angular = np.clip(angular.astype(float), -self._max_angular, self._max_angular)
        return linear, angular, led.astype(np.uint8)

    def _absorb(self, states: list[State]) -> tuple[Observation, Events]:
        """Take the worlds' states in, in contract units; this tick's observation and events."""
        n, u, sensor = self.robots, self._unit, self.config.sensor
        parts = list(zip(*states, strict=True))
        proximity = np.concatenate(parts[0]) * self._read
        blob_state = np.concatenate(parts[1])
        blob_heading = np.concatenate(parts[2])
        pose = np.concatenate(parts[3])
        pose[:, :2] /= u
        pose[:, 2] = _wrap(pose[:, 2])
        hit = proximity <= sensor.range_max
        floor = sensor.range_min if sensor.clamp_below_min else 0.0
        seen = hit & (blob_state >= 0)
        self._ranges = np.where(hit, np.maximum(proximity, floor), np.inf)
        self._kinds = np.where(seen, KIND_ROBOT, np.where(hit, KIND_WALL, KIND_NONE)).astype(
            np.uint8
        )
        relative = _wrap(blob_heading - pose[:, 2:3])
        self._heading = np.where(seen, relative, np.nan)
        self._state = np.where(seen, blob_state, 0).astype(np.uint8)
        self._pose = pose
        self._carrying = np.concatenate(parts[4]).astype(bool)
        self._pucks = np.stack(parts[6]) / u
        self._delivered = np.stack(parts[7]).astype(np.int64)
        events = Events(
            picked_up=np.zeros(self.rows, dtype=bool),
            delivered=np.zeros(self.rows, dtype=bool),
            delivered_base=np.full(self.rows, -1, dtype=np.int64),
        )
        deliveries, pickups = [], []
        for w, records in enumerate(parts[5]):
            for kind, robot, x, y, base in records.tolist():
                row = w * n + int(robot)
                if kind == 0:
                    events.delivered[row] = True
                    events.delivered_base[row] = int(base)
                    deliveries.append(Event("delivery", self.tick, row, x / u, y / u, int(base)))
                else:
                    events.picked_up[row] = True
                    pickups.append(Event("pickup", self.tick, row, x / u, y / u, -1))
        events.records.extend(sorted(deliveries, key=lambda e: e.robot))
        events.records.extend(sorted(pickups, key=lambda e: e.robot))
        return self._observation(copy=False), events

    def _observation(self, *, copy: bool) -> Observation:
        def own(array: np.ndarray) -> np.ndarray:
            return array.copy() if copy else array

        return Observation(
            tick=self.tick,
            time=self.tick * self.config.dt,
            ranges=own(self._ranges),
            kinds=own(self._kinds),
            neighbour_heading=own(self._heading),
            neighbour_state=own(self._state),
            pose=self._pose.copy(),
            carrying=self._carrying.copy(),
        )


class ArgosWorld(OneWorld):
    """One ARGoS foraging world of `robots` robots: an `ArgosWorldBatch` of one world.

    It runs in this process when this process's ARGoS is free (or runs the same
    experiment), else in a worker process (`ArgosWorldBatch`'s `local`).
    """

    def __init__(self, config: WorldConfig, robots: int, *, local: bool | None = None) -> None:
        self._batch = ArgosWorldBatch(config, robots, 1, local=local)
        self.config, self.robots = config, robots

    def close(self) -> None:
        """Stop the worker process, if the world runs in one."""
        self._batch.close()
