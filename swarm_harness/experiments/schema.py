"""The experiment file: a typed, frozen description of a sweep, loaded from YAML.

An experiment names the arenas, robot counts and seeds to sweep, the paper's
protocol (learning phase, evaluation phase, learning-curve window) and a list
of *comparisons*. Each comparison is one kind of figure of the paper (e.g.
"modular vs the baselines") and expands to methods x rewards x action spaces.
A run that appears in several comparisons (modular with the delta reward is in
all of them) is run once.

Loading goes through `swarm_contracts.configio`, so an unknown key, a wrong type or
an out-of-range value is a `ConfigError` naming the file and the dotted key.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Field, field_validator, model_validator

from swarm_contracts.configio import Config, ConfigError, load
from swarm_rl import registry

__all__ = [
    "ACTIONS",
    "DEFAULT_READING",
    "REWARDS",
    "Comparison",
    "Execution",
    "Experiment",
    "Protocol",
    "Reading",
    "Seeds",
    "Sweep",
    "Variant",
    "load_experiment",
]

Method = Annotated[str, AfterValidator(registry.check_name)]
"""A registered method's name (`swarm_rl.registry`)."""
Reward = Literal["delta", "omega", "ei"]
Actions = Literal["vectorial", "algorithmic"]
Arena = Literal["arena1", "arena2", "arena3"]
Scalar = bool | int | float | str

REWARDS: tuple[str, ...] = Reward.__args__
ACTIONS: tuple[str, ...] = Actions.__args__


def __getattr__(name: str) -> Any:
    # METHODS and LEARNING_METHODS (methods with a learning phase; the others run the
    # evaluation phase only) follow the registry
    if name == "METHODS":
        return registry.names()
    if name == "LEARNING_METHODS":
        return frozenset(registry.learning_names())
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


class Seeds(Config):
    """The root seeds of a sweep: `first`, `first + 1`, ..., `first + count - 1`."""

    first: int = Field(0, ge=0)
    """The first root seed."""
    count: int = Field(20, ge=1)
    """How many consecutive seeds (the paper: 20)."""

    def values(self) -> tuple[int, ...]:
        """The seeds, in order."""
        return tuple(range(self.first, self.first + self.count))


class Sweep(Config):
    """The axes shared by every comparison: arenas x robot counts x seeds."""

    arenas: tuple[Arena, ...] = ("arena1", "arena2", "arena3")
    """Arenas to run (the paper: all three)."""
    robots: tuple[int, ...] = (4, 8, 12, 16, 20, 24, 28, 32, 36)
    """Numbers of robots (the paper: 4 to 36 in steps of 4)."""
    seeds: Seeds = Seeds()
    """Root seeds; each seed places the pucks and the robots."""

    @field_validator("arenas", "robots")
    @classmethod
    def _distinct(cls, value: tuple) -> tuple:
        if not value:
            raise ValueError("must not be empty")
        if len(set(value)) != len(value):
            raise ValueError(f"has repeated entries: {list(value)}")
        return value

    @field_validator("robots")
    @classmethod
    def _positive(cls, value: tuple[int, ...]) -> tuple[int, ...]:
        bad = [n for n in value if n < 1]
        if bad:
            raise ValueError(f"robot counts must be at least 1, got {bad}")
        return value


class Protocol(Config):
    """The paper's protocol (Section 5): learn, then stop learning and evaluate."""

    learning_hours: float = Field(12.0, ge=0.0)
    """Simulated hours of the learning phase (the paper: 12). Non-learning methods run
    the same time as a warm-up (nothing learns, the world runs), so that every
    method starts its evaluation from comparable worlds."""
    evaluation_minutes: float = Field(20.0, gt=0.0)
    """Simulated minutes of the evaluation phase, learning off (the paper: 20)."""
    curve_window_minutes: float = Field(20.0, gt=0.0)
    """Width of a learning-curve window in simulated minutes (pucks per window)."""


class Execution(Config):
    """How runs are grouped into work items; does not change any result."""

    rows_per_batch: int = Field(360, ge=1)
    """Robots per work item: runs that differ only in their seed are stacked into one
    WorldBatch of about this many robots in all (at least one world). A work item
    is the unit of parallelism and of resumption; bigger batches run faster per
    robot-step, smaller ones lose less work when a sweep is killed."""


class Variant(Config):
    """A robot-configuration variant of the learning methods within a comparison."""

    label: str = ""
    """Added to the line label, e.g. "sigma in steps" (empty: no suffix)."""
    robot: dict[str, Scalar] = Field(default_factory=dict)
    """Dotted robot-configuration keys set for this variant, e.g.
    ``council.sigma_unit: step``; applied over the experiment's `robot`."""


class Reading(Config):
    """One reading of the model (e.g. what a clear learner votes): overrides for some methods.

    Every comparison's lines are run under every reading of the experiment.
    The overrides are not checked here: a key that the world or robot
    configuration does not have fails when `run` builds every run's
    configuration, before anything is simulated.
    """

    name: str = Field(pattern=r"^[a-z][a-z0-9_]*$")
    """Identifier, used in figure file names and the results' `reading` column."""
    label: str = ""
    """Human-readable name for the report (default: the name)."""
    description: str = ""
    """What this reading says, and which sentence of the paper it reads."""
    world: dict[str, Scalar] = Field(default_factory=dict)
    """Dotted world-configuration keys (world.yaml) set by this reading."""
    robot: dict[str, Scalar] = Field(default_factory=dict)
    """Dotted robot-configuration keys (robot.yaml) set by this reading; applied over
    the experiment's and the variant's."""
    applies_to: tuple[Method, ...] | None = None
    """Methods whose runs take the overrides (default: all). For the others the run is
    the base reading's run (or the first reading's): same settings, same run id, run once."""
    base: str | None = None
    """A reading listed before this one that this one extends: the base's overrides
    first, this reading's over them; methods outside `applies_to` run the base's runs.
    None: no base (methods outside `applies_to` run the first reading's runs)."""

    def applies(self, method: str) -> bool:
        """Whether this reading's overrides apply to `method`'s runs."""
        return self.applies_to is None or method in self.applies_to

    @property
    def title(self) -> str:
        """The label, or the name."""
        return self.label or self.name


DEFAULT_READING = Reading(name="default")
"""The reading of an experiment that names none: no overrides."""


class Comparison(Config):
    """One kind of figure: every method x reward x action space listed here."""

    name: str = Field(pattern=r"^[a-z][a-z0-9_]*$")
    """Identifier, used in figure file names (lower case, digits, underscores)."""
    title: str = ""
    """Human-readable title for the figures."""
    methods: tuple[Method, ...]
    """Collision-avoidance methods."""
    rewards: tuple[Reward, ...] = ("delta",)
    """Rewards of the learning methods (ignored by the non-learning ones)."""
    actions: tuple[Actions, ...] = ("vectorial",)
    """Action spaces of the learning methods (ignored by the non-learning ones)."""
    variants: tuple[Variant, ...] = (Variant(),)
    """Robot-configuration variants of the learning methods, one line each (e.g. the
    council's sigma in degrees and in steps)."""

    @field_validator("methods", "rewards", "actions", "variants")
    @classmethod
    def _nonempty(cls, value: tuple) -> tuple:
        if not value:
            raise ValueError("must not be empty")
        return value


class Experiment(Config):
    """A whole experiment file."""

    name: str = Field(pattern=r"^[a-z][a-z0-9_]*$")
    """Identifier of the experiment (lower case, digits, underscores)."""
    description: str = ""
    """What this experiment is for."""
    sweep: Sweep = Sweep()
    """Arenas, robot counts and seeds."""
    protocol: Protocol = Protocol()
    """Learning and evaluation phases."""
    execution: Execution = Execution()
    """Batching of runs into work items."""
    world: dict[str, Scalar] = Field(default_factory=dict)
    """Dotted world-configuration keys set for every run (e.g. ``pucks: 20``)."""
    robot: dict[str, Scalar] = Field(default_factory=dict)
    """Dotted robot-configuration keys set for every run."""
    comparisons: tuple[Comparison, ...]
    """The figures to produce; their runs are the sweep."""
    readings: tuple[Reading, ...] = (DEFAULT_READING,)
    """Readings of the model, each run with every comparison's lines; the first is the
    reference (the report shows it in full, the others by the claims matrix and
    the key tables)."""

    @model_validator(mode="after")
    def _unique_names(self) -> Experiment:
        for section in ("comparisons", "readings"):
            names = [c.name for c in getattr(self, section)]
            if not names:
                raise ValueError(f"{section}: at least one is needed")
            repeated = sorted({n for n in names if names.count(n) > 1})
            if repeated:
                raise ValueError(f"{section}: repeated names {repeated}")
        earlier: set[str] = set()
        for reading in self.readings:
            if reading.base is not None and reading.base not in earlier:
                raise ValueError(
                    f"readings: {reading.name}: base {reading.base!r} is not a reading listed "
                    "before it"
                )
            earlier.add(reading.name)
        return self

    def reading(self, name: str | None = None) -> Reading:
        """The reading called `name` (None: the first, the reference reading)."""
        if name is None:
            return self.readings[0]
        for reading in self.readings:
            if reading.name == name:
                return reading
        known = ", ".join(r.name for r in self.readings)
        raise ConfigError(f"experiment {self.name}: no reading {name!r} (readings: {known})")


def load_experiment(path: str | Path) -> Experiment:
    """Load and validate an experiment file; errors name the file and the key."""
    experiment = load(Experiment, path)
    for index, comparison in enumerate(experiment.comparisons):
        fused = [m for m in comparison.methods if registry.get(m).per_sensor]
        if fused and "algorithmic" in comparison.actions:
            raise ConfigError(
                f"{path}: comparisons.{index}.actions: the {fused[0]} method needs vectorial "
                "actions (the council fuses headings; algorithms cannot be fused)"
            )
    return experiment
