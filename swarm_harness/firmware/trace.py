"""Decision traces of real runs in fixed mode: the equivalence tests' input.

`record` runs the in-process world (`sim_world.WorldBatch`) with a
`RobotBatch` of the modular method in ``ucb.arithmetic: fixed`` and
returns the trace records of docs/model.md ("Trace files"): the
configuration ``C``, then per robot ``R`` and its ``D`` (decision inputs and
the Python mode's action and votes) and ``L`` (update) records in order.
The last ticks run with learning off, so greedy decisions are covered.
Records are read from the batch's `decisions` after every tick (whichever core
runs it, compiled by default), so the robot core carries no tracing code.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path

from sim_world import WorldBatch, load_world_config
from swarm_contracts.configio import with_overrides
from swarm_rl.config import RobotConfig
from swarm_rl.fixedpoint import pcg32
from swarm_rl.fixedpoint.modular import FixedModular
from swarm_rl.records import Decisions
from swarm_rl.robot import ArenaGeometry, RobotBatch


def fixed_config(overrides: dict | None = None) -> RobotConfig:
    """The robot configuration in fixed mode, with `overrides` (dotted keys)."""
    return with_overrides(RobotConfig(), {"ucb.arithmetic": "fixed", **(overrides or {})})


def _append(
    decisions: Decisions | None, per_row: list[list[str]], n: list[int], dt: float
) -> None:
    """Append the records of the stages that began in one tick (`RobotBatch.decisions`).

    Per row, as the method saw them: the update of the stage that ended (``L``,
    learning on and a stage remembered; C and P in ms, the n of that stage's
    start, kept in `n`), then the decision (``D``).
    """
    if decisions is None:
        return
    d = decisions
    dt_ms = round(dt * 1000.0)
    for k, row in enumerate(d.rows.tolist()):
        if d.learning and d.previous_valid[k]:
            # C and P are whole ticks times dt: the division gives the ticks back exactly
            c = round(d.previous_collision_time[k] / dt) * dt_ms
            p = round(d.previous_productive_time[k] / dt) * dt_ms
            per_row[row].append(f"L {c} {p} {n[row]}")
        n[row] = int(d.robots_in_collision[k])
        fields = (
            int(d.learning),
            *d.sensor_state[k].tolist(),
            int(d.full_state[k]),  # the block mask: bit i for sensor i
            int(d.action[k]),
            *d.votes[k].tolist(),
        )
        per_row[row].append("D " + " ".join(map(str, fields)))


def record(
    *,
    robots: int = 36,
    seeds: Sequence[int] = (0, 1),
    ticks: int = 3000,
    learning_ticks: int | None = None,
    overrides: dict | None = None,
    arena: str = "arena1",
    progress: bool = False,
) -> list[str]:
    """The trace records (lines without newlines) of one batched run in fixed mode.

    `learning_ticks` (default: 80% of `ticks`) run with learning on, the rest
    greedy. `overrides` are robot settings (e.g. ``{"council.clear_vote": "heading"}``).
    """
    config = fixed_config(overrides)
    learning_ticks = ticks * 4 // 5 if learning_ticks is None else learning_ticks
    world_config = load_world_config(arena=arena)
    seeds = [int(s) for s in seeds]
    world = WorldBatch(world_config, robots, len(seeds))
    obs, _ = world.reset(seeds=seeds)
    batch = RobotBatch.for_worlds(
        config, ArenaGeometry.from_arena(world_config.arena), seeds, robots, dt=world_config.dt
    )
    per_row: list[list[str]] = [[] for _ in range(batch.size)]
    n = [0] * batch.size
    steps = range(ticks)
    if progress:
        from tqdm import tqdm

        steps = tqdm(steps, desc="trace", unit="tick")
    for tick in steps:
        batch.learning = tick < learning_ticks
        obs, _ = world.step(batch.act(obs))
        _append(batch.decisions, per_row, n, world_config.dt)
    settings = FixedModular(config, 1).settings
    lines = [
        "# fixed-point modular learner trace (docs/model.md, Trace files): "
        f"{arena}, {robots} robots, seeds {seeds}, {ticks} ticks, learning {learning_ticks}",
        f"# settings: {overrides or {}}",
        settings.record(),
    ]
    for row, (seed, robot) in enumerate(zip(batch.streams.seeds, batch.robot_ids, strict=True)):
        if robot == 0:
            lines.append(f"# world seed {seed}")
        initstate, initseq = pcg32.seed_pair(int(seed), int(robot))
        lines.append(f"R {robot} {initstate} {initseq}")
        lines += per_row[row]
    return lines


def write(path: str | Path, lines: Iterable[str]) -> Path:
    """Write trace records to `path`, one per line."""
    path = Path(path)
    path.write_text("".join(f"{line}\n" for line in lines))
    return path


def read(path: str | Path) -> list[str]:
    """The records of a trace file (comments and blank lines dropped)."""
    text = Path(path).read_text().splitlines()
    return [line for line in text if line.strip() and not line.startswith("#")]
