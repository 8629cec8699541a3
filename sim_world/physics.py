"""One pymunk Space per world: walled square arena, disc robots driven by velocity.

Robots are dynamic frictionless discs; the walls are four thick static boxes
just outside the arena (thick, so no robot can tunnel through). State goes
in and out through `pymunk.batch` in Chipmunk's body order, which is the
order robots were added followed by the space's static body; `ArenaSpace` checks
that order when it is built. Pucks are not bodies (robots drive over them).

Drive model: at the start of each tick the robot's velocity is set (by
`sim_world.world`) to the command: linear speed along the heading at
mid-tick, less its part into bodies the robot touches, and the turn rate.
Then the space takes `substeps` steps of dt / substeps. Contacts change the
velocity within the tick; the next tick's command replaces it. No threads: Chipmunk's
threaded solver is not deterministic.
"""

from __future__ import annotations

import numpy as np
import pymunk
import pymunk.batch as pb

from sim_world.config import WorldConfig

__all__ = ["SPARE_ROWS", "ArenaSpace"]

_POSE = pb.BodyFields.ANGLE | pb.BodyFields.POSITION
_DRIVE = pb.BodyFields.VELOCITY | pb.BodyFields.ANGULAR_VELOCITY
SPARE_ROWS = 4
_WALL_THICKNESS = 0.5  # m, far more than a robot moves in a step


def _check_layouts() -> None:
    # The code below indexes the batch records as [angle, x, y] and [vx, vy, w].
    pose = pb.get_body_layout(_POSE)
    drive = pb.get_body_layout(_DRIVE)
    ok = (
        pose[pb.BodyFields.ANGLE] == (0, 1)
        and pose[pb.BodyFields.POSITION] == (1, 2)
        and drive[pb.BodyFields.VELOCITY] == (0, 2)
        and drive[pb.BodyFields.ANGULAR_VELOCITY] == (2, 1)
    )
    if not ok:
        raise RuntimeError(f"pymunk {pymunk.version}: pymunk.batch layout changed; pin 7.4.0")


_check_layouts()


class ArenaSpace:
    """The physics of one world with `poses.shape[0]` robots at `poses` (x, y, theta)."""

    def __init__(
        self,
        config: WorldConfig,
        poses: np.ndarray,
        drive: np.ndarray | None = None,
        pose_rows: np.ndarray | None = None,
    ) -> None:
        """`drive` ((robots + 1, 3)) and `pose_rows` ((robots + 1 + SPARE_ROWS, 3)), optional,
        are C-contiguous float arrays to use as `drive` and for `pose` (a batch of
        worlds passes slices of its own arrays, to fill and read them all at once).
        """
        physics = config.physics
        self.robots = poses.shape[0]
        self.substep = config.dt / physics.substeps
        self.substeps = physics.substeps
        space = pymunk.Space(threaded=False)
        space.collision_slop = physics.collision_slop
        space.collision_bias = physics.collision_bias
        space.iterations = physics.iterations
        self._add_walls(space, config.arena.side)
        radius, mass = config.body_radius, config.robot.mass
        moment = pymunk.moment_for_circle(mass, 0.0, radius)
        bodies = []
        for x, y, theta in poses:
            body = pymunk.Body(mass, moment)
            body.position = (float(x), float(y))
            body.angle = float(theta)
            shape = pymunk.Circle(body, radius)
            shape.friction = 0.0  # contacts push, they do not turn a robot
            shape.elasticity = 0.0
            space.add(body, shape)
            bodies.append(body)
        self.space = space
        self._attach(drive, pose_rows, [b.id for b in bodies] + [space.static_body.id])
        space.step(0.0)  # runs pymunk's one-off checks of the new bodies

    def _attach(self, drive: np.ndarray | None, pose_rows: np.ndarray | None, ids: list) -> None:
        """The batch I/O buffers over `self.space`, whose bodies must be in order `ids`."""
        space = self.space
        self._out = pb.Buffer()
        # One drive record per body, the static body's last and always zero:
        # set_space_bodies reads a record for every body in the space.
        self.drive = self._buffer(drive, self.robots + 1)
        self._in = pb.Buffer()
        self._in.set_float_buf(self.drive)
        self._check_order(ids)
        # theta, x, y per body, and spare rows: Chipmunk's append grows (moves)
        # an array that is about to fill up, which must not happen to numpy's.
        self._pose_rows = self._buffer(pose_rows, self.robots + 1 + SPARE_ROWS)
        self.pose = self._pose_rows[: self.robots + 1]
        self._fast = None
        if _FastIO.available():
            self._fast = _FastIO(space, self.drive, self._pose_rows)

    def clone(self, drive: np.ndarray | None = None, pose_rows: np.ndarray | None = None):
        """An independent copy of this world's physics in its current state.

        The space is copied whole (`pymunk.Space.copy`: bodies, shapes and the
        cached contacts the solver warm-starts from), so the copy driven by the
        same velocities continues bit-identically. `drive` and `pose_rows` as in
        the constructor.
        """
        copy = object.__new__(ArenaSpace)
        copy.robots, copy.substep, copy.substeps = self.robots, self.substep, self.substeps
        copy.space = self.space.copy()
        robots = [b for b in copy.space.bodies if b.body_type == pymunk.Body.DYNAMIC]
        copy._attach(drive, pose_rows, [b.id for b in robots] + [copy.space.static_body.id])
        return copy

    @staticmethod
    def _buffer(given: np.ndarray | None, rows: int) -> np.ndarray:
        if given is None:
            return np.zeros((rows, 3))
        ok = given.shape == (rows, 3) and given.dtype == np.float64
        if not ok or not given.flags.c_contiguous:
            raise ValueError(f"ArenaSpace buffers must be C-contiguous float64 ({rows}, 3)")
        given[:] = 0.0
        return given

    @staticmethod
    def _add_walls(space: pymunk.Space, side: float) -> None:
        t = _WALL_THICKNESS
        boxes = (
            ((-t, -t), (0.0, -t), (0.0, side + t), (-t, side + t)),
            ((side, -t), (side + t, -t), (side + t, side + t), (side, side + t)),
            ((-t, -t), (side + t, -t), (side + t, 0.0), (-t, 0.0)),
            ((-t, side), (side + t, side), (side + t, side + t), (-t, side + t)),
        )
        for corners in boxes:
            wall = pymunk.Poly(space.static_body, corners)
            wall.friction = 0.0
            wall.elasticity = 0.0
            space.add(wall)

    def _check_order(self, ids: list[int]) -> None:
        self._out.clear()
        pb.get_space_bodies(self.space, pb.BodyFields.BODY_ID, self._out)
        got = np.frombuffer(self._out.int_buf(), dtype=np.uintp).tolist()
        if got != ids:
            raise RuntimeError("pymunk.batch body order is not the insertion order")

    def step(self, out: np.ndarray) -> None:
        """Advance one tick with the velocities in ``self.drive[:-1]`` (vx, vy, w).

        Writes the new poses as rows (theta, x, y) into `out`, shape (robots, 3).
        """
        self.advance()
        out[:] = self.pose[: self.robots]

    def advance(self) -> None:
        """`step`, leaving the new poses (theta, x, y) in ``self.pose[:-1]`` only."""
        if self._fast is not None:
            self._fast.step(self.substep, self.substeps)
            return
        space = self.space
        pb.set_space_bodies(space, _DRIVE, self._in)
        for _ in range(self.substeps):
            space.step(self.substep)
        self._out.clear()
        pb.get_space_bodies(space, _POSE, self._out)
        self.pose[:] = np.frombuffer(self._out.float_buf()).reshape(-1, 3)


class _FastIO:
    """The same tick as `ArenaSpace.step`'s public-API path, without its per-call overhead.

    `pymunk.batch` and `Space.step` rebuild their C arguments on every call;
    with 20 worlds of 3 substeps that is a good part of a tick. This calls
    the same Chipmunk functions with arguments built once, and lets Chipmunk
    read the drive records from, and write the poses straight into, numpy
    arrays. It relies on pymunk 7.4.0 internals (pinned in requirements);
    `available` falls back to the public path if they are missing.
    """

    def __init__(self, space: pymunk.Space, drive: np.ndarray, pose: np.ndarray) -> None:
        from pymunk._chipmunk_cffi import ffi, lib

        self._lib, self._space = lib, space._space
        self._drive_buf, self._pose_buf = pb.Buffer(), pb.Buffer()
        self._drive_buf.set_float_buf(drive)
        self._pose_buf.set_float_buf(pose)
        self._set = self._batch_data(ffi, _DRIVE, self._drive_buf)
        self._get = self._batch_data(ffi, _POSE, self._pose_buf)
        self._set_func = ffi.addressof(lib, "pmSpaceBodySetIteratorFuncBatched")
        self._get_func = ffi.addressof(lib, "pmSpaceBodyGetIteratorFuncBatched")
        self._floats = (self._drive_buf._float_arr, self._pose_buf._float_arr)
        self._pose_address = self._pose_buf._float_arr.arr

    @staticmethod
    def _batch_data(ffi: object, fields: pb.BodyFields, buffer: pb.Buffer) -> object:
        data = ffi.new("pmBatchedData *")
        data.fields = fields.value
        data.floatArray = buffer._float_arr
        data.intArray = buffer._int_arr
        return data

    @staticmethod
    def available() -> bool:
        """True when the pymunk internals this class uses are present."""
        try:
            from pymunk._chipmunk_cffi import lib

            needed = ("cpSpaceStep", "cpSpaceEachBody", "pmSpaceBodySetIteratorFuncBatched")
            return pymunk.version == "7.4.0" and all(hasattr(lib, n) for n in needed)
        except ImportError:
            return False

    def step(self, dt: float, substeps: int) -> None:
        """Set the drive records, step `substeps` times by `dt`, read the poses."""
        lib, space = self._lib, self._space
        drive, pose = self._floats
        drive.num = 0  # the setter reads records from index num on
        lib.cpSpaceEachBody(space, self._set_func, self._set)
        for _ in range(substeps):
            lib.cpSpaceStep(space, dt)
        pose.num = 0  # the getter appends from index num on; the array has room
        lib.cpSpaceEachBody(space, self._get_func, self._get)
        if pose.arr != self._pose_address:
            raise RuntimeError("pymunk moved the pose array; pin pymunk 7.4.0")
