"""The modular method's fixed-point mode (``ucb.arithmetic: fixed``): learners plus council.

`swarm_rl.methods.modular.ModularMethod` hands its decisions and updates to a
`FixedModular` when the setting is ``fixed``. The float settings are
quantised once here (`Settings`), the control period becomes whole
milliseconds, and every decision draws r1 and r2 from the robot's PCG32
(docs/model.md, "The fixed-point modular learner").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from swarm_contracts.types import SENSORS

from .. import actions, encodings
from ..council import clear_votes
from ..encodings import CREDIT_EXECUTED
from ..methods.base import Choice, StageInput, Transition
from ..states import STATES_PER_SENSOR
from .arith import kernel_q, quantise
from .learner import FixedCTUCB1, council, council_rows, reward_rate

if TYPE_CHECKING:
    from ..config import RobotConfig

_SHIFTS = 3 * np.arange(SENSORS)


def whole_ms(dt: float) -> int:
    """The world's tick `dt` (s) in whole ms; any other tick is refused (ValueError)."""
    ms = round(dt * 1000.0)
    if ms < 1 or abs(dt * 1000.0 - ms) > 1e-9 * ms:
        raise ValueError(
            f"ucb.arithmetic: fixed needs a tick of a whole number of ms, got world.dt = {dt!r} s"
        )
    return ms


@dataclass(frozen=True)
class Settings:
    """The quantised configuration (`sl_config` in C; the trace's C record); the settings
    given by name are their codes (`swarm_rl.encodings`)."""

    states: int
    rate_q: int
    exploration_q: int
    alpha_q: int
    beta_q: int
    reward: int
    bonus_scale: int
    credit: int
    clear_vote: int
    weights: tuple[int, ...]
    """The council kernel W[0..4]."""

    @classmethod
    def from_config(cls, config: RobotConfig) -> Settings:
        """Quantise `config` (round half to even of x * 65536)."""
        ucb, cc = config.ucb, config.council
        return cls(
            states=STATES_PER_SENSOR[config.method.state],
            rate_q=quantise(ucb.rate),
            exploration_q=quantise(ucb.exploration),
            alpha_q=quantise(config.reward.alpha),
            beta_q=quantise(config.reward.beta),
            reward=encodings.REWARD.code(config.reward.kind),
            bonus_scale=encodings.BONUS_SCALE.code(ucb.bonus_scale),
            credit=encodings.CREDIT.code(cc.credit),
            clear_vote=encodings.CLEAR_VOTE.code(cc.clear_vote),
            weights=tuple(int(w) for w in kernel_q(cc.sigma, cc.sigma_unit)),
        )

    def codes(self) -> tuple[int, int, int, int]:
        """The named settings' codes (`sl_config`'s): reward, bonus_scale, credit, clear_vote."""
        return (self.reward, self.bonus_scale, self.credit, self.clear_vote)

    def record(self) -> str:
        """The trace's configuration line: ``C S rate_q ... W4``."""
        fields = (self.states, self.rate_q, self.exploration_q, self.alpha_q, self.beta_q)
        return "C " + " ".join(map(str, (*fields, *self.codes(), *self.weights)))


class FixedModular:
    """The fixed-point learners and council of B robots (a `ModularMethod`'s engine)."""

    def __init__(self, config: RobotConfig, robots: int) -> None:
        self.settings = s = Settings.from_config(config)
        bonus_scale = encodings.BONUS_SCALE.name(s.bonus_scale)
        self.learner = FixedCTUCB1(
            robots, SENSORS, s.states, SENSORS, s.rate_q, s.exploration_q, bonus_scale
        )
        self.council_rows = council_rows(s.weights)
        self.clear_votes = clear_votes(s.clear_vote)
        self.dt_ms: int | None = None
        """The world's tick in whole ms (`set_dt`): the stages' durations, C and P, in ms."""

    def set_dt(self, dt: float) -> None:
        """The world's tick, s; ValueError unless it is a whole number of ms."""
        self.dt_ms = whole_ms(dt)

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        """Decision steps 1-4 for the robots of `stage`."""
        r1, r2 = self.learner.draws(stage.rows).T
        votes = np.repeat(self.clear_votes, len(stage.rows), axis=0)
        robot, sensor = stage.block.nonzero()
        if robot.size:
            offsets = (r1[robot] >> _SHIFTS[sensor]) & 7
            votes[robot, sensor] = self.learner.choose(
                stage.rows[robot],
                sensor,
                stage.sensor_state[robot, sensor],
                offsets,
                greedy=not learning,
            )
        fused, action = council(votes, self.council_rows, r2)
        dist = fused / np.add.reduce(fused, axis=1, keepdims=True).astype(np.float64)
        heading = actions.vectorial_heading(action)
        return Choice(action, heading, dist, np.ones(len(action), dtype=bool), votes)

    def learn(self, done: Transition) -> None:
        """Update steps 1-4 with the finished stages (integer ticks from the stage book)."""
        s = self.settings
        c_ms = done.c_ticks * self.dt_ms
        p_ms = done.p_ticks * self.dt_ms
        x = reward_rate(s.reward, c_ms, p_ms, done.n, s.alpha_q, s.beta_q)
        arms = done.action[:, None] if s.credit == CREDIT_EXECUTED else done.votes
        self.learner.update(done.rows, done.sensor_state, arms, x)
