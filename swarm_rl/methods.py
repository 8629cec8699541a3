"""The collision-avoidance methods: random, dynamic window, modular, and the full-state learners.

Each method class declares itself (name, label, learns, action space, state
representation, memory layout, configuration sections) in its class
attributes; `swarm_rl.registry` lists them (docs/methods.md: adding one).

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

from . import actions, council, registry, rewards
from .config import CouncilConfig, QLearningCTConfig, RLearningConfig, UCBConfig
from .learners import CTUCB1, QLearningCT, RLearning
from .learners.common import offsets_from_uniform
from .states import FULL_STATES, SENSORS, STATES_PER_SENSOR

if TYPE_CHECKING:
    from swarm_contracts.configio import Config

    from .config import RobotConfig

UNIFORMS = 4
_SHIFTS = 3 * np.arange(SENSORS)  # 8 tie-break offsets of 3 bits each from one draw
_OWN_DIRECTION = np.arange(SENSORS)[None, :]
_AHEAD = np.zeros((1, SENSORS), dtype=_OWN_DIRECTION.dtype)  # vectorial action 0: keep going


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

    @classmethod
    def layouts(cls, variant: str | None = None) -> dict[str, Layout]:
        """Learner state per robot for each ``method.state`` setting the method knows
        (under the `variants` entry `variant`, None: the defaults)."""
        return {"binary": Layout(0)}

    def __init__(self, config: RobotConfig, robots: int) -> None:
        self.config = config
        self.robots = robots

    def learner_arrays(self) -> dict[str, np.ndarray]:
        """Learner state by name (empty for non-learning methods)."""
        return {}

    def bind(self, seeds: np.ndarray, robot_ids: np.ndarray) -> None:
        """Called once by `RobotBatch` with each row's world seed and robot id (B,)."""

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        """The action for each robot of `stage`."""
        raise NotImplementedError

    def learn(self, done: Transition) -> None:
        """Update the learner(s) with finished stages (no-op without a learner)."""


class RandomMethod(Method):
    """A uniformly random heading of the 8."""

    name = "random"
    label = "Random"

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        m = len(stage.rows)
        action = offsets_from_uniform(stage.uniforms[:, 1], self.actions)
        dist = np.full((m, self.actions), 1.0 / self.actions)
        heading = actions.vectorial_heading(action)
        return Choice(action, heading, dist, np.zeros(m, dtype=bool))


class DynamicWindowMethod(Method):
    """The free sector closest to the current heading (no learning)."""

    name = "dynamic_window"
    label = "Dynamic window"
    uses_surroundings = True

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        m = len(stage.rows)
        action = actions.dynamic_window(
            stage.ranges, self.config.avoidance.dynamic_window_clearance
        )
        dist = np.zeros((m, self.actions))
        dist[np.arange(m), action] = 1.0
        return Choice(action, actions.vectorial_heading(action), dist, np.ones(m, dtype=bool))


class ModularMethod(Method):
    """The paper's method: one CT-UCB1 learner per sensor, fused by the council."""

    name = "modular"
    label = "Modular"
    learns = True
    per_sensor = True
    state_name = None
    sections: ClassVar[dict[str, type[Config]]] = {"ucb": UCBConfig, "council": CouncilConfig}
    variants: ClassVar[dict[str, dict]] = {"fixed": {"ucb.arithmetic": "fixed"}}
    generator_arrays: ClassVar[tuple[str, ...]] = ("pcg_state", "pcg_inc")

    @classmethod
    def layouts(cls, variant: str | None = None) -> dict[str, Layout]:
        from .fixedpoint.learner import FixedCTUCB1

        table = FixedCTUCB1 if variant == "fixed" else CTUCB1
        bonus = UCBConfig().bonus_scale
        return {
            state: Layout(
                SENSORS * per,
                table.table_shapes(1, SENSORS, per, cls.actions, bonus),
                exact=variant == "fixed",
            )
            for state, per in STATES_PER_SENSOR.items()
            if variant != "fixed" or state != "kind"  # kind: the float learner only
        }

    def __init__(self, config: RobotConfig, robots: int) -> None:
        super().__init__(config, robots)
        states = STATES_PER_SENSOR[config.method.state]
        ucb = config.ucb
        self.fixed = None
        if ucb.arithmetic == "fixed":
            if config.method.state == "kind":  # beyond the paper: the float learner only
                raise ValueError("method.state 'kind' runs with ucb.arithmetic 'float' only")
            from .fixedpoint.modular import FixedModular

            self.fixed = FixedModular(config, robots)
            self.learner = self.fixed.learner
            return
        self.learner = CTUCB1(
            robots, SENSORS, states, self.actions, ucb.rate, ucb.exploration, ucb.bonus_scale
        )
        self.kernel = council.kernel(config.council.sigma, config.council.sigma_unit)
        # a clear learner's fixed vote: its sensor's own direction, or the robot's heading
        self.clear_votes = _OWN_DIRECTION if config.council.clear_vote == "sector" else _AHEAD
        self.per_time = not rewards.is_rate(config.reward)
        # readings beyond the paper (docs/model.md): which learners are asked, their weight
        self.asks_walls = config.method.state == "kind"
        self.confidence = config.council.blocked_weight == "confidence"

    def learner_arrays(self) -> dict[str, np.ndarray]:
        return self.learner.arrays()

    def bind(self, seeds: np.ndarray, robot_ids: np.ndarray) -> None:
        if self.fixed is not None:
            self.learner.seed(seeds, robot_ids)  # each robot's own PCG32

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        if self.fixed is not None:
            return self.fixed.decide(stage, learning)
        # 8 tie-break offsets in 0..7 from one draw: 3 bits each
        bits = (stage.uniforms[:, 2] * 2**24).astype(np.int64)
        offsets = (bits[:, None] >> _SHIFTS) & 7
        # a clear sensor's learner recommends its own direction (paper Section 4.1);
        # only the blocked sensors' learners are asked (the others' answers are unused)
        votes = np.repeat(self.clear_votes, len(stage.rows), axis=0)
        asked = stage.sensor_state > 0 if self.asks_walls else stage.block
        robot, sensor = asked.nonzero()
        if robot.size:
            votes[robot, sensor] = self.learner.choose(
                stage.rows[robot],
                stage.sensor_state[robot, sensor],
                offsets[robot, sensor],
                greedy=not learning,
                learners=sensor,
            )
        if self.confidence:
            dist = council.weighted_distribution(votes, self.kernel, self._weights(stage, asked))
        else:
            dist = council.distribution(votes, self.kernel)
        action = council.sample(dist, stage.uniforms[:, 3])
        heading = actions.vectorial_heading(action)
        return Choice(action, heading, dist, np.ones(len(action), dtype=bool), votes)

    def _weights(self, stage: StageInput, asked: np.ndarray) -> np.ndarray:
        """The council's confidence weights (M, 8) of the asked learners' votes."""
        counts = self.learner.counts[stage.rows[:, None], np.arange(SENSORS), stage.sensor_state]
        seen = np.add.reduce(counts, axis=2)
        return council.confidence_weights(asked, seen, self.config.council.confidence_stages)

    def learn(self, done: Transition) -> None:
        if self.fixed is not None:
            self.fixed.learn(done)
            return
        # the stage's reward goes to all 8 learners, no credit assignment
        # credit "executed": one arm, the action taken, for all 8 learners
        executed = self.config.council.credit == "executed"
        arms = done.action[:, None] if executed else done.votes
        sample = done.utility / done.duration if self.per_time else done.utility
        self.learner.update(done.rows, done.sensor_state, arms, sample)


class _FullStateMethod(Method):
    """Shared by the learners over the 256 full boolean states."""

    learns = True
    state_name = "full"
    epsilon = 0.0

    @classmethod
    def layouts(cls, variant: str | None = None) -> dict[str, Layout]:
        # the full extended state (9^8 states) is counted, never allocated
        return {
            state: Layout(count, cls._table_shapes(count), state == "binary")
            for state, count in (("binary", FULL_STATES), ("extended", 9**SENSORS))
        }

    @classmethod
    def _table_shapes(cls, states: int) -> dict:
        raise NotImplementedError

    def learner_arrays(self) -> dict[str, np.ndarray]:
        return self.learner.arrays()

    def _choose(self, stage: StageInput, learning: bool) -> tuple:
        eps = self.epsilon if learning else 0.0
        return self.learner.choose(stage.rows, stage.full_state, eps, stage.uniforms[:, :3])


class RLearningMethod(_FullStateMethod):
    """R-learning over 256 states choosing among the 8 headings."""

    name = "r_learning"
    label = "R-learning"
    sections: ClassVar[dict[str, type[Config]]] = {"r_learning": RLearningConfig}

    @classmethod
    def _table_shapes(cls, states: int) -> dict:
        return RLearning.table_shapes(1, states, cls.actions)

    def __init__(self, config: RobotConfig, robots: int) -> None:
        super().__init__(config, robots)
        cfg = config.r_learning
        self.epsilon = cfg.epsilon
        self.learner = RLearning(
            robots, FULL_STATES, self.actions, cfg.alpha, cfg.beta, cfg.myopic
        )

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        action, greedy, dist = self._choose(stage, learning)
        return Choice(action, actions.vectorial_heading(action), dist, greedy)

    def learn(self, done: Transition) -> None:
        self.learner.update(
            done.rows,
            done.full_state,
            done.action,
            done.utility,
            done.next_full_state,
            done.greedy,
        )


class QLearningCTMethod(_FullStateMethod):
    """Continuous-time Q-learning over 256 states choosing among the 8 headings."""

    name = "q_learning_ct"
    label = "CT Q-learning"
    sections: ClassVar[dict[str, type[Config]]] = {"q_learning_ct": QLearningCTConfig}

    @classmethod
    def _table_shapes(cls, states: int) -> dict:
        return QLearningCT.table_shapes(1, states, cls.actions)

    def __init__(self, config: RobotConfig, robots: int) -> None:
        super().__init__(config, robots)
        cfg = config.q_learning_ct
        self.epsilon = cfg.epsilon
        self.learner = QLearningCT(robots, FULL_STATES, self.actions, cfg.lam, cfg.discount_rate)

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        action, greedy, dist = self._choose(stage, learning)
        return Choice(action, actions.vectorial_heading(action), dist, greedy)

    def learn(self, done: Transition) -> None:
        self.learner.update(
            done.rows,
            done.full_state,
            done.action,
            done.utility,
            done.next_full_state,
            done.duration,
        )


class RLearningAlgorithmicMethod(RLearningMethod):
    """R-learning over 256 states choosing among Repel, Dynamic Window and Aggression."""

    name = "r_learning_algorithmic"
    label = "R-learning (algorithmic)"
    action_space = "algorithmic"
    uses_surroundings = True
    actions = len(actions.ALGORITHMS)

    @classmethod
    def layouts(cls, variant: str | None = None) -> dict[str, Layout]:
        return {"binary": Layout(FULL_STATES, cls._table_shapes(FULL_STATES))}

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        action, greedy, dist = self._choose(stage, learning)
        heading = actions.algorithmic_heading(
            action,
            stage.block,
            stage.ranges,
            stage.kinds,
            stage.neighbour_state,
            stage.carrying,
            stage.course,
            stage.uniforms[:, 3],
            self.config.avoidance.dynamic_window_clearance,
        )
        return Choice(action, heading, dist, greedy)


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
