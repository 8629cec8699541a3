"""The oracle arm: each learning method with a perfect learner, the bound learning can reach.

The protocol's third evaluation arm (issue 23; `bench/oracle_council.py` was
its probe). From a third identical copy of the world and robots at the end
of learning, every learner that is asked votes what dynamic window would
choose from the same readings:

- modular: every blocked sensor's learner (under ``method.state: kind`` also
  every wall sensor's: the learners that are asked) votes dynamic window's
  heading; the clear learners keep their fixed votes (``council.clear_vote``)
  and the council fuses and samples as configured (under ``blocked_weight:
  confidence`` with a sure learner's full weight). What a perfect learner
  could move through the council's structure, not more;
- the full-state learners (R-learning, CT Q-learning): the learner's action
  is dynamic window's heading;
- R-learning over algorithms: the learner always picks Dynamic Window.

The oracle is a method subclass, so `RobotBatch` runs it on its hybrid path
(compiled sensing and control around this numpy stage path): the one-pass
kernel only runs the methods it implements (`swarm_rl.compiled.one_pass`).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from swarm_rl import actions, council
from swarm_rl.methods import Choice, Method, ModularMethod, StageInput
from swarm_rl.robot import RobotBatch

__all__ = ["make_oracle", "oracle_action"]

_DW = actions.ALGORITHMS.index("dynamic_window")


def oracle_action(method: Method, stage: StageInput) -> np.ndarray:
    """Dynamic window's heading index (M,) for the robots of `stage`."""
    return actions.dynamic_window(stage.ranges, method.config.avoidance.dynamic_window_clearance)


class _OracleCouncil(ModularMethod):
    """The modular method whose blocked learners vote dynamic window's heading."""

    uses_surroundings: ClassVar[bool] = True

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        cfg = self.config.council
        clear = np.arange(8)[None, :] if cfg.clear_vote == "sector" else np.zeros((1, 8), int)
        votes = np.repeat(clear, len(stage.rows), axis=0)
        best = oracle_action(self, stage)
        asked = stage.sensor_state > 0 if self.asks_walls else stage.block
        votes = np.where(asked, best[:, None], votes)
        kernel = council.kernel(cfg.sigma, cfg.sigma_unit)
        if self.confidence:  # a perfect learner is sure: the full weight
            weights = council.confidence_weights(asked, np.ones(asked.shape), 0.0)
            dist = council.weighted_distribution(votes, kernel, weights)
        else:
            dist = council.distribution(votes, kernel)
        action = council.sample(dist, stage.uniforms[:, 3])
        heading = actions.vectorial_heading(action)
        return Choice(action, heading, dist, np.ones(len(action), dtype=bool), votes)


def _full_state_decide(self: Method, stage: StageInput, learning: bool) -> Choice:
    m = len(stage.rows)
    best = oracle_action(self, stage)
    algorithmic = self.action_space == "algorithmic"
    action = np.full(m, _DW) if algorithmic else best
    dist = np.zeros((m, self.actions))
    dist[np.arange(m), action] = 1.0
    return Choice(action, actions.vectorial_heading(best), dist, np.ones(m, dtype=bool))


def make_oracle(batch: RobotBatch) -> None:
    """Give `batch` (learning off) its method's oracle in place of its method."""
    method = batch.method
    if method.per_sensor:
        oracle: Method = _OracleCouncil(batch.config, method.robots)
    else:
        cls = type(method)
        oracle_cls = type(
            f"Oracle{cls.__name__}",
            (cls,),
            {"uses_surroundings": True, "decide": _full_state_decide},
        )
        oracle = oracle_cls(batch.config, method.robots)
    oracle.learner = method.learner  # never asked; keeps the memory accounting
    batch.method = oracle
