"""What every collision-avoidance method shares: the `Method` base and its stage API.

Each method class declares itself (name, label, learns, action space, state
representation, memory layout, configuration sections, compiled branch) in
its class attributes; `swarm_rl.registry` lists them (docs/methods.md:
adding one). The built-in methods have a file each beside this one.

A method is called only for the robots whose stage begins this tick
(`StageInput`, rows M), so its cost is paid per stage, not per tick. It
returns a `Choice`; when the next stage begins it receives the finished
stage as a `Transition` and updates its learner(s).

Uniform draws (the robot's own stream, `StageInput.uniforms` (M, 4)):
column 0 exploration test, 1 random action, 2 tie-break, 3 the council's
sample or Aggression's coin.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .. import actions, registry

if TYPE_CHECKING:
    from swarm_contracts.configio import Config

    from ..config import RobotConfig

UNIFORMS = 4


@dataclass(slots=True)
class StageInput:
    """What a method sees for the M robots whose stage begins (arrays (M, ...)).

    The surroundings (ranges ... course) are filled only for methods with
    ``uses_surroundings``: the others never read them, and a stage begins on
    most ticks of a crowded swarm, so skipping them matters.
    """

    rows: np.ndarray
    """Batch rows (M,) int."""
    block: np.ndarray
    """Robot within the collision radius per sensor (M, 8) bool."""
    sensor_state: np.ndarray
    """Per-sensor states (M, 8) int (binary, or extended for modular/extended)."""
    full_state: np.ndarray
    """Full boolean state (M,) int in 0..255."""
    uniforms: np.ndarray
    """The robot's own uniforms (M, 4) in [0, 1)."""
    ranges: np.ndarray | None = None
    """Sensor ranges (M, 8) m."""
    kinds: np.ndarray | None = None
    """Sensed kinds (M, 8)."""
    neighbour_state: np.ndarray | None = None
    """Sensed robots' LED states (M, 8)."""
    carrying: np.ndarray | None = None
    """Carrying a puck (M,) bool."""
    course: np.ndarray | None = None
    """The foraging course relative to the heading (M,) rad (Aggression's 'hold')."""


@dataclass(slots=True)
class Choice:
    """A method's decision for M robots."""

    action: np.ndarray
    """Chosen action (M,) int (heading index, or algorithm index)."""
    heading: np.ndarray
    """The action's heading relative to the robot's heading (M,) rad."""
    distribution: np.ndarray
    """The distribution the action was drawn from (M, A)."""
    greedy: np.ndarray
    """Whether the action is greedy for the learner (M,) bool (R-learning's rho)."""
    votes: np.ndarray | None = None
    """Per-sensor learners' votes (M, 8) int, modular only."""


@dataclass(slots=True)
class Transition:
    """A finished stage (s_k, a_k, reward, s_{k+1}) for M robots."""

    rows: np.ndarray
    sensor_state: np.ndarray
    full_state: np.ndarray
    action: np.ndarray
    votes: np.ndarray
    greedy: np.ndarray
    reward: np.ndarray
    """The configured reward (M,), its own convention (ei: a cost)."""
    utility: np.ndarray
    """What the learner maximises (M,)."""
    duration: np.ndarray
    """tau = C + P (M,) s."""
    next_full_state: np.ndarray
    c_ticks: np.ndarray | None = None
    """C in whole ticks (M,) int (the fixed-point mode's durations)."""
    p_ticks: np.ndarray | None = None
    """P in whole ticks (M,) int."""
    n: np.ndarray | None = None
    """Robots in the collision at the stage's start (M,) int."""


@dataclass(frozen=True)
class Layout:
    """A method's learner state per robot under one ``method.state`` setting."""

    states: int
    """Stored states over all of the robot's learners (0: no learner)."""
    shapes: dict = field(default_factory=dict)
    """Table name -> (shape with a first axis of 1 robot, numpy dtype), as `learner_arrays`."""
    implemented: bool = True
    """False for a layout that is counted in the memory table but never run (too large)."""
    exact: bool = False
    """True when the arrays already have an embedded part's widths (the fixed-point mode)."""


class Method:
    """Base of the methods: no learner, no state.

    The class attributes are the method's declaration, read by `swarm_rl.registry`.
    """

    name: ClassVar[str] = ""
    """The method's key: ``method.name`` in robot.yaml, ``methods:`` in experiment files."""
    label: ClassVar[str] = ""
    """Its name in tables and figures."""
    learns: ClassVar[bool] = False
    """Whether it has a learner (experiments give it a learning phase)."""
    action_space: ClassVar[str] = "vectorial"
    """vectorial (the 8 headings) or algorithmic (Repel, Dynamic Window, Aggression)."""
    actions: ClassVar[int] = actions.VECTORIAL_ACTIONS
    per_sensor: ClassVar[bool] = False
    """One learner per sensor (the council fuses their heading votes: vectorial only)."""
    uses_surroundings: ClassVar[bool] = False
    state_name: ClassVar[str | None] = "none"
    """The state representation saved in learner files; None: the ``method.state`` setting."""
    sections: ClassVar[dict[str, type[Config]]] = {}
    """Robot-configuration sections this method reads, and their classes."""
    variants: ClassVar[dict[str, dict]] = {}
    """Named settings (key -> value overrides) that change the learner's tables; the
    memory table and the conformance checks cover each (modular: ``fixed``)."""
    generator_arrays: ClassVar[tuple[str, ...]] = ()
    """Learner arrays that are a random generator's state: they move with learning off,
    and a policy-only load leaves them (each robot keeps its own generator)."""
    tick_kernel: ClassVar[int | None] = None
    """Its branch of the one-pass compiled tick (`swarm_rl.encodings.TICK_*`, run by
    `swarm_rl.compiled.OnePassCore`); None: the compiled core runs around its numpy
    stage path (`decide`, `learn`). Never inherited (`__init_subclass__`)."""

    def __init_subclass__(cls, **kwargs: object) -> None:
        super().__init_subclass__(**kwargs)
        # a branch reproduces one class's decide and learn: a subclass (which may change
        # them) runs its stages in numpy unless it declares a branch of its own
        if "tick_kernel" not in cls.__dict__:
            cls.tick_kernel = None

    @classmethod
    def layouts(cls, variant: str | None = None) -> dict[str, Layout]:
        """Learner state per robot for each ``method.state`` setting the method knows
        (under the `variants` entry `variant`, None: the defaults)."""
        return {"binary": Layout(0)}

    dt: float | None = None
    """The world's tick, s (`set_dt`; None until the batch knows it)."""

    def __init__(self, config: RobotConfig, robots: int) -> None:
        self.config = config
        self.robots = robots

    def set_dt(self, dt: float) -> None:
        """The world's tick, s: called by `RobotBatch` once it knows it, before any `decide`
        (ValueError when the method cannot run at that tick)."""
        self.dt = dt

    def learner_arrays(self) -> dict[str, np.ndarray]:
        """Learner state by name (empty for non-learning methods)."""
        return {}

    def bind(self, seeds: np.ndarray, robot_ids: np.ndarray) -> None:
        """Called once by `RobotBatch` with each row's world seed and robot id (B,)."""

    def compiled_tick(self) -> int | None:
        """The one-pass kernel's branch for this method under its settings (`tick_kernel`
        unless a setting has no compiled stage)."""
        return self.tick_kernel

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        """The action for each robot of `stage`."""
        raise NotImplementedError

    def learn(self, done: Transition) -> None:
        """Update the learner(s) with finished stages (no-op without a learner)."""


def make_method(config: RobotConfig, robots: int) -> Method:
    """The configured method for a batch of `robots`."""
    cls = registry.get(config.method.name)
    state = config.method.state
    layout = cls.layouts().get(state)
    if layout is None or not layout.implemented:
        runs = [m.name for m in registry.methods() if state in m.layouts()]
        runs = [m for m in runs if registry.get(m).layouts()[state].implemented]
        only = " or ".join(runs) or "no"
        note = f" (a {state} layout would need {layout.states:,} states)" if layout else ""
        raise ValueError(
            f"method.state {state!r} is only for the {only} method{'s' if len(runs) > 1 else ''},"
            f" not {config.method.name!r}{note}"
        )
    return cls(config, robots)
