"""What every registered method must do: the checks of the conformance test.

Each check takes a method's name (`swarm_rl.registry`) and raises
`AssertionError` with a message on failure, so a third-party method can run
them in its own tests (as PettingZoo's ``api_test``)::

    from swarm_rl import conformance
    conformance.check_all("my_method", tmp_path)

The robots see `swarm_rl.testing.scripted_observation` (frequent collisions,
no world needed).

- `check_declaration`: the class attributes agree with what it builds;
- `check_alone_as_in_batch`: a robot alone behaves as in a batch of several
  worlds, bit for bit (its own random stream, a robot's tables its own row);
- `check_save_load`: saving, loading into new robots and continuing gives
  the same future as never stopping;
- `check_learning_off`: with learning off the tables never change (a random
  generator's state, `generator_arrays`, moves) and no decision is marked as learning;
- `check_memory`: the learner arrays have the declared layout's names,
  shapes and types, and the memory table counts them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from swarm_contracts.configio import with_overrides

from . import memory, registry
from .config import RobotConfig
from .robot import ArenaGeometry, RobotBatch
from .testing import DT, scripted_observation, select_rows

__all__ = [
    "CHECKS",
    "GEOMETRY",
    "check_all",
    "check_alone_as_in_batch",
    "check_declaration",
    "check_learning_off",
    "check_memory",
    "check_save_load",
]

GEOMETRY = ArenaGeometry(1.2247, [[0.3, 0.3], [0.9, 0.9]], [0.15, 0.15])
"""A one-metre arena with two bases (what the robot knows of it)."""
SEEDS = (4, 11)
ROBOTS = 3


def _config(name: str, state: str = "binary", variant: str | None = None) -> RobotConfig:
    settings = {"method.name": name, "method.state": state}
    settings |= registry.get(name).variants.get(variant, {})
    return with_overrides(RobotConfig(), settings)


def _batch(name: str, state: str = "binary", *, learning: bool = True) -> RobotBatch:
    state, _, variant = state.partition("/")
    config = _config(name, state, variant or None)
    return RobotBatch.for_worlds(config, GEOMETRY, SEEDS, ROBOTS, dt=DT, learning=learning)


def _drive(batch: RobotBatch, ticks: range) -> np.ndarray:
    commands = []
    for tick in ticks:
        cmd = batch.act(scripted_observation(tick, batch.size))
        commands.append(np.concatenate([cmd.linear, cmd.angular, cmd.led.astype(float)]))
    return np.array(commands)


def _states(name: str) -> list[str]:
    """The runnable state settings, and ``state/variant`` for each of the method's variants."""
    cls = registry.get(name)
    return [
        f"{state}/{variant}" if variant else state
        for variant in (None, *cls.variants)
        for state, layout in (cls.layouts(variant) if variant else cls.layouts()).items()
        if layout.implemented
    ]


def check_declaration(name: str) -> None:
    """Name, label, learning flag and state name agree with the batch the method builds."""
    cls = registry.get(name)
    assert cls.name == name and cls.label, f"{name}: needs a name and a label"
    for state in _states(name):
        batch = _batch(name, state)
        assert type(batch.method) is cls, f"{name}: builds {type(batch.method).__name__}"
        assert bool(batch.learner_arrays()) == cls.learns, f"{name}: learns vs learner arrays"
        assert batch.method.action_space == cls.action_space


def check_alone_as_in_batch(name: str, ticks: int = 600) -> None:
    """Two robots alone act as their rows of a 2-world batch, tick by tick, bit for bit."""
    for state in _states(name):
        batch = _batch(name, state)
        alone = {
            row: RobotBatch(batch.config, GEOMETRY, [SEEDS[row // ROBOTS]], [row % ROBOTS], dt=DT)
            for row in (1, 5)
        }
        decisions = 0
        for tick in range(ticks):  # more than two 256-tick blocks of draws
            obs = scripted_observation(tick, batch.size)
            cmd = batch.act(obs)
            decisions += 0 if batch.decisions is None else len(batch.decisions)
            for row, robot in alone.items():
                single = robot.act(select_rows(obs, [row]))
                for field in ("linear", "angular", "led"):
                    assert getattr(single, field)[0] == getattr(cmd, field)[row], (
                        f"{name}/{state}: row {row} differs alone at tick {tick} ({field})"
                    )
        assert decisions > 100, f"{name}/{state}: only {decisions} decisions in {ticks} ticks"
        for row, robot in alone.items():
            for table, array in robot.learner_arrays().items():
                assert np.array_equal(array[0], batch.learner_arrays()[table][row]), (
                    f"{name}/{state}: table {table} of row {row} differs alone"
                )


def check_save_load(name: str, directory: str | Path) -> None:
    """Save after 300 ticks, load into new robots: the next 400 ticks are the same."""
    for state in _states(name):
        straight = _batch(name, state)
        _drive(straight, range(0, 300))  # not a multiple of the 256-tick draw block
        path = Path(directory) / f"conformance-{name}-{state.replace('/', '-')}.npz"
        straight.save(path)
        future = _drive(straight, range(300, 700))
        resumed = _batch(name, state)
        resumed.load(path)
        assert np.array_equal(_drive(resumed, range(300, 700)), future), (
            f"{name}/{state}: a loaded batch does not continue as the saved one"
        )
        for table, array in straight.learner_arrays().items():
            assert np.array_equal(array, resumed.learner_arrays()[table]), f"{name}: {table}"


def check_learning_off(name: str) -> None:
    """Learn 300 ticks, then 300 ticks with learning off: the tables stay as they were."""
    for state in _states(name):
        batch = _batch(name, state)
        _drive(batch, range(0, 300))
        batch.learning = False
        before = {table: array.copy() for table, array in batch.learner_arrays().items()}
        for tick in range(300, 600):
            batch.act(scripted_observation(tick, batch.size))
            if batch.decisions is not None:
                assert not batch.decisions.learning, f"{name}: a decision learns"
        for table, array in batch.learner_arrays().items():
            if table not in batch.method.generator_arrays:  # draws go on, learning or not
                assert np.array_equal(before[table], array), f"{name}/{state}: {table} changed"


def check_memory(name: str) -> None:
    """The learner arrays are the declared layout's, and the memory table has the row."""
    cls = registry.get(name)
    rows = {(row.method, row.state): row for row in memory.rows()}
    for state in _states(name):
        plain, _, variant = state.partition("/")
        layout = (cls.layouts(variant) if variant else cls.layouts())[plain]
        arrays = _batch(name, state).learner_arrays()
        assert set(arrays) == set(layout.shapes), f"{name}/{state}: tables {sorted(arrays)}"
        for table, (shape, dtype) in layout.shapes.items():
            array = arrays[table]
            assert (array.shape[1:], array.dtype) == (tuple(shape[1:]), np.dtype(dtype)), (
                f"{name}/{state}: {table} is {array.dtype}{array.shape[1:]} per robot, "
                f"declared {np.dtype(dtype)}{tuple(shape[1:])}"
            )
        per_robot = sum(int(array[0].nbytes) for array in arrays.values())
        row = rows[name, state if cls.learns else "none"]
        assert row.bytes_here == per_robot, f"{name}/{state}: memory table {row.bytes_here} B"
        assert (row.states > 0) == cls.learns, f"{name}/{state}: declared {row.states} states"


CHECKS = (
    check_declaration,
    check_alone_as_in_batch,
    check_learning_off,
    check_memory,
)
"""The checks that need only the method's name (`check_save_load` needs a directory too)."""


def check_all(name: str, directory: str | Path) -> None:
    """Every check on method `name`; `directory` receives the saved state files."""
    for check in CHECKS:
        check(name)
    check_save_load(name, directory)
