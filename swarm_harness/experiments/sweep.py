"""Expanding an experiment into runs, and grouping runs into batched work items.

A *run* is one world with one swarm and one seed, through the whole protocol.
Its identity (`RunSpec`) is every setting that can change its result; its id
is a hash of those settings, so it does not depend on the order of the
experiment file, on other runs, or on how runs are batched. That is what lets
an interrupted sweep skip exactly the runs it finished.

A *task* is a batch of runs that share an arena, a robot count and the phase
lengths, so they can be stacked into one `WorldBatch`; the runs of one method
(and reward and variant) among them share one batch of robots.
"""

from __future__ import annotations

import functools
import hashlib
import json
from collections.abc import Iterable
from dataclasses import asdict, dataclass, field, replace

from sim_world.config import WorldConfig, load_world_config
from swarm_contracts.configio import with_overrides
from swarm_harness.experiments.schema import Comparison, Experiment, Reading
from swarm_rl import registry

__all__ = [
    "Line",
    "RunSpec",
    "Task",
    "expand",
    "lines_of",
    "make_tasks",
    "runs_of_line",
    "world_config",
]

NOT_APPLICABLE = "none"
"""Reward / action space recorded for methods that do not learn."""


@dataclass(frozen=True)
class RunSpec:
    """Every setting of one run. Frozen and hashable; `run_id` is stable."""

    arena: str
    robots: int
    method: str
    reward: str
    actions: str
    seed: int
    learning_hours: float
    """The learning phase; for non-learning methods a warm-up of the same length."""
    evaluation_minutes: float
    curve_window_minutes: float
    world: tuple[tuple[str, object], ...] = ()
    """Sorted (dotted key, value) pairs set in the world configuration."""
    robot: tuple[tuple[str, object], ...] = ()
    """Sorted (dotted key, value) pairs set in the robot configuration."""
    reading: str = field(default="default", compare=False)
    """The (first) reading that asks for this run; not part of its identity: a run
    that several readings share is one run."""

    @property
    def learns(self) -> bool:
        """Whether this run has a learning phase."""
        return registry.get(self.method).learns

    @property
    def run_id(self) -> str:
        """A 16-hex-digit hash of every setting: equal settings, equal id."""
        identity = asdict(self)
        del identity["reading"]
        text = json.dumps(identity, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    @property
    def legacy_id(self) -> str | None:
        """The id this run had before non-learners warmed up (their learning_hours was
        0), so that stores of that protocol stay readable; None for learning methods."""
        if self.learns or self.learning_hours == 0.0:
            return None
        return replace(self, learning_hours=0.0).run_id

    @property
    def batch_key(self) -> tuple:
        """What runs sharing one WorldBatch must have in common: arena, robot count,
        world settings and phase lengths (methods and seeds may differ)."""
        ticks = (self.learning_ticks, self.evaluation_ticks, self.window_ticks)
        return (self.arena, self.robots, self.world, *ticks)

    @property
    def robot_key(self) -> tuple:
        """What runs sharing one RobotBatch must have in common (besides `batch_key`)."""
        return (self.method, self.reward, self.actions, self.robot)

    @property
    def dt(self) -> float:
        """The world's tick, s: ``world.dt`` of world.yaml under the run's world overrides
        (the one key; the robots are given it too, `protocol.Swarms.build`)."""
        return world_config(self).dt

    @property
    def learning_ticks(self) -> int:
        """Ticks of the learning phase (the warm-up of non-learning methods)."""
        return round(self.learning_hours * 3600.0 / self.dt)

    @property
    def evaluation_ticks(self) -> int:
        """Ticks of the evaluation phase."""
        return round(self.evaluation_minutes * 60.0 / self.dt)

    @property
    def window_ticks(self) -> int:
        """Ticks of one learning-curve window."""
        return max(1, round(self.curve_window_minutes * 60.0 / self.dt))

    @property
    def robot_steps(self) -> int:
        """Robot-steps of the whole run (robots x ticks), the unit of cost; learning
        methods run the evaluation three times (learned and fresh tables, the oracle)."""
        evaluations = 3 if self.learns else 1
        return self.robots * (self.learning_ticks + evaluations * self.evaluation_ticks)

    def settings(self) -> dict[str, object]:
        """The settings as one flat row with the run id (overrides as JSON text)."""
        row = {"run_id": self.run_id, **asdict(self)}
        row["world"] = json.dumps(dict(self.world), sort_keys=True)
        row["robot"] = json.dumps(dict(self.robot), sort_keys=True)
        return row


@dataclass(frozen=True)
class Task:
    """A batch of runs with one `batch_key` (one WorldBatch); one unit of work."""

    runs: tuple[RunSpec, ...]

    @property
    def task_id(self) -> str:
        """Stable id: the hash of the run ids in the batch."""
        text = ",".join(run.run_id for run in self.runs)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    @property
    def robot_steps(self) -> int:
        """Robot-steps of every run in the batch."""
        return sum(run.robot_steps for run in self.runs)


@dataclass(frozen=True)
class Line:
    """One line of a comparison's figure: a method with its reward, actions, variant."""

    comparison: str
    method: str
    reward: str
    actions: str
    variant: str
    """The variant's label ("" for none)."""
    robot: tuple[tuple[str, object], ...]
    """Robot-configuration overrides of this line (empty for non-learning methods)."""

    @property
    def learns(self) -> bool:
        """Whether the line's method has a learning phase."""
        return registry.get(self.method).learns


def _pairs(*mappings: dict[str, object]) -> tuple[tuple[str, object], ...]:
    merged: dict[str, object] = {}
    for mapping in mappings:
        merged.update(mapping)
    return tuple(sorted(merged.items()))


def lines_of(experiment: Experiment, comparison: Comparison) -> list[Line]:
    """The distinct lines of `comparison`: methods x rewards x actions x variants.

    Non-learning methods ignore the reward, the action space and the variants:
    they give one line each, recorded with reward and actions "none". A method
    whose own action space is algorithmic (`r_learning_algorithmic`) always uses it.
    """
    seen: dict[Line, None] = {}
    for method in comparison.methods:
        declared = registry.get(method)
        if not declared.learns:
            seen[Line(comparison.name, method, NOT_APPLICABLE, NOT_APPLICABLE, "", ())] = None
            continue
        for reward in comparison.rewards:
            for actions in comparison.actions:
                if declared.action_space == "algorithmic":
                    actions = "algorithmic"
                for variant in comparison.variants:
                    robot = _pairs(experiment.robot, variant.robot)
                    line = Line(comparison.name, method, reward, actions, variant.label, robot)
                    seen[line] = None
    return list(seen)


def runs_of_line(
    experiment: Experiment,
    line: Line,
    arena: str,
    robots: int,
    reading: Reading | None = None,
) -> list[RunSpec]:
    """The runs (one per seed) of `line` in `arena` with `robots` robots under `reading`.

    `reading` None is the experiment's first (reference) reading. Its world
    and robot overrides apply only to the methods in its `applies_to`; the
    other methods' runs are the reference reading's (same ids, run once).
    """
    protocol = experiment.protocol
    name, world_over, robot_over = _effective(experiment, reading or experiment.reading(), line)
    world = _pairs(experiment.world, world_over)
    robot = _pairs(dict(line.robot), robot_over)
    return [
        RunSpec(
            arena=arena,
            robots=robots,
            method=line.method,
            reward=line.reward,
            actions=line.actions,
            seed=seed,
            learning_hours=protocol.learning_hours,
            evaluation_minutes=protocol.evaluation_minutes,
            curve_window_minutes=protocol.curve_window_minutes,
            world=world,
            robot=robot,
            reading=name,
        )
        for seed in experiment.sweep.seeds.values()
    ]


def _effective(experiment: Experiment, reading: Reading, line: Line) -> tuple[str, dict, dict]:
    """(reading whose run this is, world overrides, robot overrides) of `line` under `reading`.

    A reading that does not apply to the line's method gives its base's run (no base:
    the first reading's); one that applies adds its overrides over its base's.
    """
    first = experiment.reading()
    base = experiment.reading(reading.base) if reading.base is not None else None
    if not reading.applies(line.method):
        fallback = base or (first if reading is not first else None)
        return _effective(experiment, fallback, line) if fallback else (reading.name, {}, {})
    world, robot = {}, {}
    if base is not None:
        _, world, robot = _effective(experiment, base, line)
    return reading.name, {**world, **reading.world}, {**robot, **reading.robot}


def expand(experiment: Experiment, readings: Iterable[str] | None = None) -> list[RunSpec]:
    """Every distinct run of the experiment (of the named `readings`; default all),
    each once, in a stable order; a run shared by readings records the first."""
    chosen = [experiment.reading(name) for name in readings] if readings else None
    unique: dict[str, RunSpec] = {}
    for reading in chosen or experiment.readings:
        for comparison in experiment.comparisons:
            for line in lines_of(experiment, comparison):
                for arena in experiment.sweep.arenas:
                    for robots in experiment.sweep.robots:
                        for run in runs_of_line(experiment, line, arena, robots, reading):
                            unique.setdefault(run.run_id, run)
    return list(unique.values())


def make_tasks(runs: Iterable[RunSpec], rows_per_batch: int) -> list[Task]:
    """Batch runs into tasks of about `rows_per_batch` robots each.

    Runs with equal `batch_key` can share a WorldBatch; sorted by method and
    seed, each such group is cut into the fewest contiguous tasks of at most
    max(1, rows_per_batch // robots) worlds, as even as possible. Tasks are
    ordered most expensive first, so that the long ones start early and the
    pool does not end waiting on one straggler.
    """
    groups: dict[tuple, list[RunSpec]] = {}
    for run in runs:
        groups.setdefault(run.batch_key, []).append(run)
    tasks = []
    for members in groups.values():
        members.sort(key=lambda r: (json.dumps(r.robot_key), r.seed))
        most = max(1, rows_per_batch // members[0].robots)
        count = -(-len(members) // most)
        for part in range(count):
            start, stop = len(members) * part // count, len(members) * (part + 1) // count
            tasks.append(Task(tuple(members[start:stop])))
    tasks.sort(key=lambda t: (-t.robot_steps, t.task_id))
    return tasks


def world_config(run: RunSpec) -> WorldConfig:
    """The world configuration of `run`: the packaged world.yaml, its arena, its overrides."""
    return _world_config(run.arena, json.dumps(dict(run.world), sort_keys=True))


@functools.cache
def _world_config(arena: str, overrides: str) -> WorldConfig:
    config = load_world_config(arena=arena)
    if world := json.loads(overrides):
        config = with_overrides(config, world, "experiment file: world")
    return config
