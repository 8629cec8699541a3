"""The compiled paths of `RobotBatch.act` (numba, `swarm_rl.kernels`).

`RobotBatch(..., core=...)` picks the implementation: ``python`` runs the numpy
reference; ``compiled`` and ``auto`` (the default) a compiled one, the numpy
path only when numba does not import (``compiled`` then raises). Every path
gives the same commands, decisions, learner tables and stage counters, to the
bit (`test/robot/test_robot_core_paths.py`, `bench/digest.py`).

- `OnePassCore` (``batch.core == "compiled"``): the modular method with float
  arithmetic, under every reading the configuration offers (binary and
  extended states, bonus_scale range and std, council sigma_unit deg and step,
  credit executed and vote, clear_vote sector and heading, rewards delta,
  omega and ei, avoidance.end and collision_ends, learning on and off), and
  the random and dynamic-window methods: the whole tick, stages included, in
  one pass over the rows.
- `FixedPassCore` (``batch.core == "compiled"``): the same for the modular
  method with ``ucb.arithmetic: fixed`` under the same readings
  (`swarm_rl.fixedpoint.kernels.fixed_tick`: the integer learner, council and
  PCG32 draws of docs/model.md, "The fixed-point modular learner").
- `TwoPassCore` (``batch.core == "hybrid"``): the other methods (R-learning,
  CT Q-learning, R-learning over algorithms, the methods registered from
  outside): sensing,
  stage bookkeeping and the home headings compiled, then the method's numpy
  stage path (`RobotBatch.begin_stages`) for the rows whose
  stage begins, then steering and control compiled.

The kernels work in place on the batch's own arrays (the stage book, the
learner's tables, the foraging arrays), so `counters`, `learner_arrays`,
save, load and resume see one state whichever path runs. The observation's
pose is read as float64 (the world's and the ROS messages' type).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from swarm_contracts.types import Command

from . import encodings as enc
from .records import Decisions

if TYPE_CHECKING:
    from .robot import RobotBatch

CORES = ("auto", "compiled", "python")
"""The values of `RobotBatch`'s ``core`` keyword."""


def one_pass(batch: RobotBatch) -> bool:
    """Whether `batch`'s method has a branch in the whole-tick kernels under its settings
    (`Method.compiled_tick`: modular, float or fixed arithmetic, random, dynamic window)."""
    return batch.method.compiled_tick() is not None


def select(batch: RobotBatch, core: str) -> OnePassCore | TwoPassCore | None:
    """The compiled core for `batch` under ``core`` (auto, compiled, python), or None."""
    if core not in CORES:
        raise ValueError(f"core must be one of {CORES}, got {core!r}")
    if core == "python":
        return None
    try:
        import numba  # noqa: F401
    except ImportError as error:  # pragma: no cover - numba is a dependency
        if core == "compiled":
            raise ValueError(f"core 'compiled' needs numba ({error})") from error
        return None
    if not one_pass(batch):
        return TwoPassCore(batch)
    fixed = getattr(batch.method, "fixed", None) is not None  # ucb.arithmetic: fixed
    return FixedPassCore(batch) if fixed else OnePassCore(batch)


def warm_up(core: str, *, fixed: bool = False) -> None:
    """Load the kernels now (from numba's cache, or compile them) unless ``core`` is python.

    For a process that must answer its first tick at once: a ROS controller
    calls it before it announces itself (about 1.5 s of CPU with the cache).
    `fixed`: the fixed-point modular method's kernel too.
    """
    if core not in CORES:
        raise ValueError(f"core must be one of {CORES}, got {core!r}")
    if core == "python":
        return
    try:
        from . import kernels
    except ImportError as error:  # pragma: no cover - numba is a dependency
        if core == "compiled":
            raise ValueError(f"core 'compiled' needs numba ({error})") from error
        return
    kernels.warm_up()
    if fixed:
        from .fixedpoint import kernels as fixed_kernels

        fixed_kernels.warm_up()


class _Core:
    """What both compiled paths bind once per batch: parameters, the batch's arrays."""

    name = ""

    def __init__(self, batch: RobotBatch) -> None:
        from . import kernels as k

        self.batch = batch
        self.method = batch.method
        """The method this core was built for (`RobotBatch` rebuilds it for another)."""
        config, s = batch.config, batch.settings
        fc = config.foraging
        fp = np.zeros(15)
        fp[k.F_DT] = s.dt
        fp[k.F_WANDER_P] = s.wander_p
        fp[k.F_TWO_WANDER] = 2.0 * s.wander_turn
        fp[k.F_WANDER] = s.wander_turn
        fp[k.F_TWO_SPREAD] = 2.0 * s.wall_spread
        fp[k.F_SPREAD] = s.wall_spread
        fp[k.F_TURN_LIMIT] = s.turn_limit
        fp[k.F_GAIN] = fc.heading_gain
        fp[k.F_W_MAX] = s.w_max
        fp[k.F_CRUISE] = fc.cruise_speed
        fp[k.F_ALPHA] = config.reward.alpha
        fp[k.F_BETA] = config.reward.beta
        ip = np.zeros(11, dtype=np.int64)
        ip[k.I_ACTION_TICKS] = s.action_ticks
        ip[k.I_ESCAPE_TICKS] = s.escape_ticks
        ip[k.I_AVOID_END] = enc.AVOIDANCE_END.code(config.avoidance.end)
        ip[k.I_COLLISION_ENDS] = enc.COLLISION_ENDS.code(config.avoidance.collision_ends)
        ip[k.I_STATE] = enc.STATE_EXTENDED if s.extended else enc.STATE_BINARY
        ip[k.I_REWARD] = enc.REWARD.code(config.reward.kind)
        self._fp, self._ip = fp, ip
        self._radius = np.float32(s.radius)  # the readings are compared at float32
        self.geometry = batch.geometry
        """The geometry the kernels were given (None until a ROS controller hears its arena)."""
        self._centres = (
            None
            if batch.geometry is None
            else np.ascontiguousarray(batch.geometry.base_centres, dtype=np.float64)
        )
        self._foraging = batch.foraging.kernel_arrays()
        b = batch.size
        self._sensor_shapes, self._pose_shape, self._row_shape = ((b, 8),) * 4, (b, 3), (b,)
        self._dt = s.dt

    def _inputs(self, obs: object) -> tuple[int, tuple]:
        """The tick and the kernel's observation arrays, checked as `RobotBatch.check` does
        (which runs, and raises its error, when something is off)."""
        ranges = np.ascontiguousarray(obs.ranges, dtype=np.float32)
        kinds = np.ascontiguousarray(obs.kinds, dtype=np.uint8)
        heading = np.ascontiguousarray(obs.neighbour_heading, dtype=np.float64)
        pose = np.ascontiguousarray(obs.pose, dtype=np.float64)
        carrying = np.ascontiguousarray(obs.carrying, dtype=np.bool_)
        tick = int(obs.tick)
        expected = tick * self._dt
        time = obs.time
        if not isinstance(time, float):
            time = float(np.ravel(time)[0])
        shapes = (ranges.shape, kinds.shape, heading.shape, np.shape(obs.neighbour_state))
        if (
            shapes != self._sensor_shapes
            or pose.shape != self._pose_shape
            or carrying.shape != self._row_shape
            or abs(time - expected) > 1e-6 * max(1.0, expected)
        ):
            self.batch.check(obs)  # raises
        return tick, (ranges, kinds, heading, pose, carrying)


class OnePassCore(_Core):
    """The whole tick in one kernel (`kernels.modular_tick`): modular (float), random and
    dynamic window."""

    name = "compiled"

    def __init__(self, batch: RobotBatch) -> None:
        from . import kernels as k

        super().__init__(batch)
        config, method = batch.config, batch.method
        ip = self._ip
        ip[k.I_METHOD] = method.compiled_tick()
        self._fp[k.F_CLEARANCE] = config.avoidance.dynamic_window_clearance
        book = batch.book
        learns = ip[k.I_METHOD] == enc.TICK_MODULAR  # the one branch with a learner
        if learns:
            learner = method.learner
            self._fp[k.F_RATE] = learner.rate
            self._fp[k.F_EXPLORATION] = learner.exploration
            ip[k.I_BONUS_SCALE] = enc.BONUS_SCALE.code(learner.bonus_scale)
            ip[k.I_CREDIT] = method.credit
            ip[k.I_PER_TIME] = method.per_time
            ip[k.I_CLEAR_VOTE] = enc.CLEAR_VOTE.code(config.council.clear_vote)
            stats = learner.rate_stats if learner.rate_stats is not None else np.zeros((1, 3))
            tables = (learner.values, learner.counts, learner.rate_min, learner.rate_max, stats)
            weights = np.ascontiguousarray(method.kernel, dtype=np.float64)
        else:  # no learner: tables of the right types, never read
            counts = np.zeros((1, 8, 2, 8), dtype=np.int64)
            tables = (np.zeros((1, 8, 2, 8)), counts, np.zeros(1), np.zeros(1), np.zeros((1, 3)))
            weights = np.ones((8, 8))
        self._votes = learns  # the other branches' records have no votes
        self._kernel = k.modular_tick
        self._entry = None
        self._buffers = k.decision_buffers
        self._out = self._buffers(batch.size)
        self._method_name = config.method.name
        self._bound = (
            self._radius,
            self._fp,
            ip,
            self._centres,
            weights,
            self._foraging,
            (book.stage, book.stage_start, book.clear_tick, book.previous, book.totals),
            tables,
        )

    def act(self, obs: object) -> Command:
        """`RobotBatch.act` for this batch, compiled."""
        batch = self.batch
        tick, arrays = self._inputs(obs)
        b = batch.size
        command = (np.empty(b), np.empty(b), np.empty(b, dtype=np.uint8))
        out = self._out
        args = (tick, batch.learning, *arrays, batch.streams.next(), *self._bound, command, out)
        m = self._entry(*args) if self._entry is not None else self._call(args)
        batch.decisions = None if m == 0 else self._decisions(tick, m, out)
        return Command(linear=command[0], angular=command[1], led=command[2])

    def _call(self, args: tuple) -> int:
        """The first tick's kernel call; `act` calls its compiled entry point afterwards.

        numba's dispatcher finds the compiled version from the arguments' types at
        every call, about 5 us for these 18 arguments; the types never change
        (`_inputs` fixes each array's dtype and layout), so the version found on
        the first call is called directly afterwards.
        """
        kernel = self._kernel
        m = kernel(*args)
        compiled = kernel.overloads.get(tuple(kernel.typeof_pyval(a) for a in args))
        self._entry = getattr(compiled, "entry_point", None)
        return m

    def _decisions(self, tick: int, m: int, out: tuple) -> Decisions:
        """The record of the M stages the kernel began (its buffers are the record's)."""
        batch = self.batch
        self._out = self._buffers(batch.size)  # the record keeps these
        if m < batch.size:
            out = tuple(a[:m] for a in out)
        rows = out[0]
        return Decisions(
            tick=tick,
            time=tick * self._dt,
            method=self._method_name,
            action_space=batch.method.action_space,
            learning=batch.learning,
            rows=rows,
            robot_ids=batch.robot_ids[rows],
            stage=out[1],
            sensor_state=out[2],
            full_state=out[3],
            votes=out[4] if self._votes else None,
            distribution=out[5],
            action=out[6],
            robots_in_collision=out[7],
            previous_valid=out[8],
            previous_collision_time=out[9],
            previous_productive_time=out[10],
            previous_reward=out[11],
        )


class FixedPassCore(OnePassCore):
    """The whole tick of the fixed-point modular method in one kernel
    (`fixedpoint.kernels.fixed_tick`); `act` and the decisions are `OnePassCore`'s."""

    def __init__(self, batch: RobotBatch) -> None:
        from . import kernels as k
        from .fixedpoint import kernels as fk

        _Core.__init__(self, batch)
        fixed = batch.method.fixed
        arrays = fixed.learner.arrays()
        unused = {  # the other bonus scale's statistics: of the right types, never read
            "rate_min": np.zeros(1, np.int32),
            "rate_max": np.zeros(1, np.int32),
            "stat_n": np.zeros(1, np.uint32),
            "stat_mean": np.zeros(1, np.int32),
            "stat_m2": np.zeros(1, np.int64),
        }
        tables = tuple(arrays.get(name, unused.get(name)) for name in fk.TABLES)
        book = batch.book
        self._votes = True
        self._kernel = fk.fixed_tick
        self._entry = None
        self._buffers = k.decision_buffers
        self._out = self._buffers(batch.size)
        self._method_name = batch.config.method.name
        self._bound = (
            self._radius,
            self._fp,
            self._ip,
            self._centres,
            fk.parameters(fixed.settings, fixed.dt_ms),
            np.ascontiguousarray(fixed.council_rows, dtype=np.int64),
            self._foraging,
            (book.stage, book.stage_start, book.clear_tick, book.previous, book.totals),
            tables,
        )


class TwoPassCore(_Core):
    """Sense and steer compiled (`kernels.sense_tick`, `steer_tick`), the stages in numpy."""

    name = "hybrid"

    def __init__(self, batch: RobotBatch) -> None:
        from . import kernels as k

        super().__init__(batch)
        b = batch.size
        self._sense, self._steer = k.sense_tick, k.steer_tick
        self._block = np.zeros((b, 8), dtype=bool)
        self._wall = np.zeros((b, 8), dtype=bool)
        self._starts = np.zeros(b, dtype=bool)
        self._home = np.zeros(b)

    def act(self, obs: object) -> Command:
        """`RobotBatch.act` for this batch: two compiled passes around the numpy stage path."""
        batch = self.batch
        tick, (ranges, kinds, _, pose, carrying) = self._inputs(obs)
        u = batch.streams.next()
        masks = (self._block, self._wall, self._starts)
        m = self._sense(
            tick,
            ranges,
            kinds,
            pose,
            self._radius,
            self._ip,
            self._centres,
            self._foraging,
            batch.book.clear_tick,
            masks,
            self._home,
        )
        batch.decisions = None
        if m:
            rows = self._starts.nonzero()[0]
            # exactly what the numpy path hands the method (its kinds as given)
            theta = pose[:, 2]
            raw_kinds = np.asarray(obs.kinds)
            batch.begin_stages(
                rows, tick, obs, self._block, ranges, raw_kinds, carrying, theta, self._home, u
            )
        b = batch.size
        command = (np.empty(b), np.empty(b), np.empty(b, dtype=np.uint8))
        self._steer(
            tick,
            pose,
            carrying,
            u,
            self._wall,
            self._home,
            self._fp,
            self._ip,
            self._foraging,
            command,
        )
        return Command(linear=command[0], angular=command[1], led=command[2])
