"""The paper's method (Section 4.1): one CT-UCB1 learner per sensor, fused by the council.

The float arithmetic is here; ``ucb.arithmetic: fixed`` hands decide and learn to
`swarm_rl.fixedpoint.modular.FixedModular`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

import numpy as np

from swarm_contracts.types import SENSORS

from .. import actions, council, encodings, rewards
from ..config import CouncilConfig, UCBConfig
from ..learners import CTUCB1
from ..states import STATES_PER_SENSOR
from .base import Choice, Layout, Method, StageInput, Transition

if TYPE_CHECKING:
    from swarm_contracts.configio import Config

    from ..config import RobotConfig

_SHIFTS = 3 * np.arange(SENSORS)  # 8 tie-break offsets of 3 bits each from one draw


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
    tick_kernel = encodings.TICK_MODULAR

    @classmethod
    def layouts(cls, variant: str | None = None) -> dict[str, Layout]:
        from ..fixedpoint.learner import FixedCTUCB1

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
            beyond = {  # the readings beyond the paper: the float learner only
                "method.state": config.method.state == "kind",
                "reward.kind": config.reward.kind == "progress",
                "council.blocked_weight": config.council.blocked_weight == "confidence",
            }
            for key, asked in beyond.items():
                if asked:
                    raise ValueError(
                        f"{key}: this reading beyond the paper runs with ucb.arithmetic "
                        "'float' only"
                    )
            from ..fixedpoint.modular import FixedModular

            self.fixed = FixedModular(config, robots)
            self.learner = self.fixed.learner
            return
        self.learner = CTUCB1(
            robots, SENSORS, states, self.actions, ucb.rate, ucb.exploration, ucb.bonus_scale
        )
        cc = config.council
        self.kernel = council.kernel(cc.sigma, cc.sigma_unit)
        # a clear learner's fixed vote: its sensor's own direction, or the robot's heading
        self.clear_votes = council.clear_votes(encodings.CLEAR_VOTE.code(cc.clear_vote))
        self.per_time = not rewards.is_rate(config.reward)
        self.credit = encodings.CREDIT.code(cc.credit)
        # readings beyond the paper (docs/model.md): which learners are asked, their weight
        self.asks_walls = config.method.state == "kind"
        self.confidence = config.council.blocked_weight == "confidence"

    def compiled_tick(self) -> int | None:
        # the readings beyond the paper have no compiled stage: they run the numpy one
        beyond = self.fixed is None and (self.asks_walls or self.confidence)
        return None if beyond or self.config.reward.kind == "progress" else self.tick_kernel

    def set_dt(self, dt: float) -> None:
        super().set_dt(dt)
        if self.fixed is not None:  # its durations are whole ms
            self.fixed.set_dt(dt)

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
        executed = self.credit == encodings.CREDIT_EXECUTED
        arms = done.action[:, None] if executed else done.votes
        sample = done.utility / done.duration if self.per_time else done.utility
        self.learner.update(done.rows, done.sensor_state, arms, sample)
