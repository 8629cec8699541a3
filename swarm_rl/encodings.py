"""The integer codes of the robot's settings: one definition for every path that decodes them.

The numpy path reads the settings as the strings of `swarm_rl.config`; the
compiled kernels (`swarm_rl.kernels`, through `swarm_rl.compiled`), the
fixed-point mode (`swarm_rl.fixedpoint`), its scalar reference
(`fixedpoint.reference`, which replays a trace's ``C`` record) and the C
library (`firmware/swarm_learner.c`, through the generated
``firmware/swarm_codes.h``) read them as small integers. Each setting's
names are listed here once, in code order (a name's code is its index), and
its codes are named after it, so that no path writes a bare 0, 1 or 2 for a
setting and a newcomer finds every reader by grepping one name.

The order is part of the traces' format and of the C API: append, never
reorder. numba freezes these ints into the compiled kernels and checks its
cache against ``kernels.py``'s time stamp only: a change here calls for
touching ``swarm_rl/kernels.py`` (as a change of `swarm_contracts.fmath`'s
series does).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "AVOIDANCE_END",
    "BONUS_RANGE",
    "BONUS_SCALE",
    "BONUS_STD",
    "CLEAR_HEADING",
    "CLEAR_SECTOR",
    "CLEAR_VOTE",
    "COLLISION_ENDS",
    "CREDIT",
    "CREDIT_EXECUTED",
    "CREDIT_VOTE",
    "C_ENDS_CLEAR",
    "C_ENDS_FORAGING",
    "ENCODINGS",
    "END_CLEAR",
    "END_TIME",
    "LEARNER_SETTINGS",
    "REWARD",
    "REWARD_DELTA",
    "REWARD_EI",
    "REWARD_OMEGA",
    "SIGMA_DEG",
    "SIGMA_STEP",
    "SIGMA_UNIT",
    "STATE",
    "STATE_BINARY",
    "STATE_EXTENDED",
    "TICK_DYNAMIC_WINDOW",
    "TICK_MODULAR",
    "TICK_RANDOM",
    "Encoding",
]


@dataclass(frozen=True)
class Encoding:
    """One setting's values in code order: ``names[code]``."""

    key: str
    """The dotted robot setting (``reward.kind``)."""
    names: tuple[str, ...]
    """Its values; a value's code is its index."""
    prefix: str
    """The C name of its codes: ``SL_<prefix>_<NAME>`` in ``firmware/swarm_codes.h``."""
    doc: str
    """What the setting says (the C header's comment)."""

    def code(self, name: str) -> int:
        """The code of value `name` (ValueError naming the setting when it is not one)."""
        try:
            return self.names.index(name)
        except ValueError:
            raise ValueError(f"{self.key} must be one of {self.names}, got {name!r}") from None

    def name(self, code: int) -> str:
        """The value of `code`."""
        return self.names[code]


REWARD = Encoding(
    "reward.kind",
    ("delta", "omega", "ei", "progress"),
    "REWARD",
    "the stage reward (progress: beyond the paper, float and numpy only).",
)
REWARD_DELTA, REWARD_OMEGA, REWARD_EI, REWARD_PROGRESS = range(len(REWARD.names))

BONUS_SCALE = Encoding(
    "ucb.bonus_scale",
    ("range", "std"),
    "BONUS",
    "the bonus's scale, the reward rates' range or twice their std.",
)
BONUS_RANGE, BONUS_STD = range(len(BONUS_SCALE.names))

CREDIT = Encoding(
    "council.credit",
    ("vote", "executed"),
    "CREDIT",
    "which arm each learner updates, its vote or the executed action.",
)
CREDIT_VOTE, CREDIT_EXECUTED = range(len(CREDIT.names))

CLEAR_VOTE = Encoding(
    "council.clear_vote",
    ("sector", "heading"),
    "CLEAR",
    "a clear sensor's fixed vote, its own sector l or 0.",
)
CLEAR_SECTOR, CLEAR_HEADING = range(len(CLEAR_VOTE.names))

SIGMA_UNIT = Encoding(
    "council.sigma_unit",
    ("deg", "step"),
    "SIGMA",
    "the council's unit of sigma and of the direction differences.",
)
SIGMA_DEG, SIGMA_STEP = range(len(SIGMA_UNIT.names))

STATE = Encoding(
    "method.state",
    ("binary", "extended", "kind"),
    "STATE",
    "the per-sensor states, binary (2 per learner), extended (9) or kind (3, beyond the paper).",
)
STATE_BINARY, STATE_EXTENDED, STATE_KIND = range(len(STATE.names))

AVOIDANCE_END = Encoding(
    "avoidance.end",
    ("time", "clear"),
    "END",
    "when an avoidance action ends, after action_time or once no sensor is blocked.",
)
END_TIME, END_CLEAR = range(len(AVOIDANCE_END.names))

COLLISION_ENDS = Encoding(
    "avoidance.collision_ends",
    ("clear", "foraging"),
    "C_ENDS",
    "when a stage's C ends, at the first clear tick or once clear and the action over.",
)
C_ENDS_CLEAR, C_ENDS_FORAGING = range(len(COLLISION_ENDS.names))

LEARNER_SETTINGS = (REWARD, BONUS_SCALE, CREDIT, CLEAR_VOTE)
"""The fixed-point learner's encoded settings, in `sl_config`'s order and the trace's C
record's (``firmware/swarm_codes.h`` defines their codes)."""
ENCODINGS = (*LEARNER_SETTINGS, SIGMA_UNIT, STATE, AVOIDANCE_END, COLLISION_ENDS)
"""Every encoded setting."""

# The branches of the one-pass kernel (`kernels.modular_tick`, ip[I_METHOD]): the stage
# of the modular method (float), the random and the dynamic-window methods. A method
# declares its branch in `Method.tick_kernel` (None: no branch, the hybrid core).
TICK_MODULAR, TICK_RANDOM, TICK_DYNAMIC_WINDOW = range(3)
