"""The collision-avoidance methods: the shared API and one file per built-in method.

- `base`: `Method` (the class attributes that declare a method), the stage API
  (`StageInput`, `Choice`, `Transition`, `Layout`, `UNIFORMS`) and `make_method`;
- `random`, `dynamic_window`: the baselines (no learner);
- `modular`: the paper's method, one CT-UCB1 learner per sensor and the council
  (its fixed-point mode: `swarm_rl.fixedpoint.modular`);
- `full_state`: what the learners over the 256 full states share;
  `r_learning`, `q_learning_ct`, `r_learning_algorithmic`: those learners.

`swarm_rl.registry.BUILTIN` lists the built-ins; docs/methods.md says how to add
one (its own file, outside this package or in it).
"""

from __future__ import annotations

from .base import UNIFORMS, Choice, Layout, Method, StageInput, Transition, make_method
from .dynamic_window import DynamicWindowMethod
from .full_state import FullStateMethod
from .modular import ModularMethod
from .q_learning_ct import QLearningCTMethod
from .r_learning import RLearningMethod
from .r_learning_algorithmic import RLearningAlgorithmicMethod
from .random import RandomMethod

__all__ = [
    "UNIFORMS",
    "Choice",
    "DynamicWindowMethod",
    "FullStateMethod",
    "Layout",
    "Method",
    "ModularMethod",
    "QLearningCTMethod",
    "RLearningAlgorithmicMethod",
    "RLearningMethod",
    "RandomMethod",
    "StageInput",
    "Transition",
    "make_method",
]
