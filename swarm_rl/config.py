"""The robot's settings: foraging, avoidance, method, reward and learner parameters.

One `RobotConfig` tree, loaded from ``config/robot.yaml`` with
`swarm_contracts.configio.load`; every reading of the paper that this project had to
decide is a key here (see docs/model.md, "## Robot"). Angles are in degrees
only in keys ending in ``_deg``; everything else is SI.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any, Literal

from pydantic import ConfigDict, Field, ValidationError, field_validator, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

from swarm_contracts.configio import (
    Config,
    ConfigError,
    add_arguments,
    load,
    overrides_from_arguments,
    packaged_config,
)

from . import registry

__all__ = [
    "AvoidanceConfig",
    "CouncilConfig",
    "ForagingConfig",
    "MethodConfig",
    "QLearningCTConfig",
    "RLearningConfig",
    "RewardConfig",
    "RobotConfig",
    "UCBConfig",
    "add_robot_arguments",
    "add_shortcut_arguments",
    "default_config_path",
    "load_robot_config",
    "robot_overrides",
]


def __getattr__(name: str) -> Any:
    # METHODS follows the registry, which fills itself on first use (not at import)
    if name == "METHODS":
        return registry.names()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


class ForagingConfig(Config):
    """The foraging state machine shared by every method (paper Section 5.1).

    The robot's tick is the world's (``world.dt``), not a robot setting: the robot
    core takes it as it takes the arena's geometry (`swarm_rl.robot.RobotBatch`'s
    ``dt``; a ROS controller from the arena's announcement).
    """

    collision_radius: float = Field(0.04, gt=0.0)
    """Metres from the body surface: a robot this close starts a stage, a wall a turn."""
    cruise_speed: float = Field(0.1, gt=0.0, le=0.25)
    """Linear speed while wandering, carrying and avoiding, m/s (Krembot top: 0.25)."""
    max_angular_speed: float = Field(6.5, gt=0.0)
    """Largest angular speed commanded, rad/s."""
    heading_gain: float = Field(10.0, gt=0.0)
    """Proportional heading controller: angular = gain * heading error, 1/s."""
    turn_in_place_deg: float = Field(30.0, gt=0.0, le=180.0)
    """Heading error above which the robot stops and turns in place, degrees."""
    wander_turn_probability: float = Field(0.1, ge=0.0, le=1.0)
    """Per tick, the chance that the random walk picks a new heading."""
    wander_max_turn_deg: float = Field(90.0, ge=0.0, le=180.0)
    """The random walk turns uniformly within +- this many degrees."""
    wall_spread_deg: float = Field(60.0, ge=0.0, le=90.0)
    """Turning back from a wall: heading + 180 deg + uniform within +- this, degrees."""
    wall_escape_time: float = Field(2.0, ge=0.0)
    """Seconds the wall-escape heading is held before wandering or homing resumes."""

    @model_validator(mode="before")
    @classmethod
    def _no_control_period(cls, data: Any) -> Any:
        # issue 26: the key of older robot.yaml files; an unknown key is an error, this
        # one says where the tick lives now
        if isinstance(data, dict) and "control_period" in data:
            raise PydanticCustomError(
                "removed_key",
                "control_period is no longer a robot setting: the tick is the world's "
                "(world.dt in world.yaml, announced by a ROS arena); remove the key",
            )
        return data


class AvoidanceConfig(Config):
    """How a chosen collision-avoidance action is executed."""

    action_time: float = Field(1.5, gt=0.0)
    """Seconds an avoidance action runs before the robot may re-decide (with
    ``end: clear``, the longest it runs)."""
    end: Literal["time", "clear"] = "clear"
    """When an avoidance action ends: after ``action_time`` (time), or at the first tick
    no sensor is blocked, ``action_time`` at most (clear)."""
    collision_ends: Literal["clear", "foraging"] = "foraging"
    """When a stage's collision time C ends: at the first tick no sensor is blocked
    (clear), or at the first tick the robot is clear and its action over, so that it
    forages again (foraging: the rest of the manoeuvre counts in C, not in P)."""
    dynamic_window_clearance: float = Field(0.1, gt=0.0)
    """Dynamic Window: a sector is free when nothing is sensed within this, metres."""


class MethodConfig(Config):
    """Which collision-avoidance method runs, on which state representation."""

    name: str = "modular"
    """A registered method's name (swarm_rl.registry: the built-ins random, dynamic_window,
    modular, r_learning, q_learning_ct, r_learning_algorithmic, and any registered through
    the swarm_rl.methods entry point group; docs/methods.md)."""
    state: Literal["binary", "extended", "kind"] = "binary"
    """Per-sensor states of the modular method: binary (2), extended (9), or kind (3:
    clear, a robot within the collision radius, a wall within it; beyond the paper,
    docs/model.md: the learners of robot and wall sensors are asked, the others vote
    as ``council.clear_vote`` says)."""

    @field_validator("name")
    @classmethod
    def _registered(cls, name: str) -> str:
        return registry.check_name(name)


class RewardConfig(Config):
    """The stage reward (paper Eq. 3, 4)."""

    kind: Literal["delta", "omega", "ei", "progress"] = "delta"
    """delta (difference reward, Eq. 4), omega (P - C, Eq. 3), ei (C / (C + P), a cost),
    or progress (beyond the paper, docs/model.md): the robot's displacement over the
    stage along the foraging course it held when the stage began (toward its base when
    carrying, its search heading otherwise), m."""
    alpha: float = Field(1.0, ge=0.0)
    """Eq. 4's alpha: rate of productivity lost per second in collision."""
    beta: float = Field(1.0, ge=0.0)
    """Eq. 4's beta: rate of productivity gained per second of foraging."""
    cbar: Literal["own"] = "own"
    """Estimate of the others' collision time in Eq. 4: 'own' = this robot's C_k."""


class UCBConfig(Config):
    """Continuous-time UCB1, one per sensor learner of the modular method."""

    rate: float = Field(0.1, gt=0.0, le=1.0)
    """Learning rate of the exponentially weighted arm value (paper: 0.1)."""
    exploration: float = Field(1.0, ge=0.0)
    """Bonus weight c: value + c * scale * sqrt(2 ln n / n_a)."""
    bonus_scale: Literal["range", "std"] = "std"
    """The bonus's scale: the range (max - min) of the reward rates the robot has seen,
    or twice their running standard deviation (std: robust to a rare outlier)."""
    arithmetic: Literal["float", "fixed"] = "float"
    """float (numpy float64), or fixed: the learners and the council in integer
    arithmetic only, Q16.16, as a robot without an FPU runs them (docs/model.md,
    "The fixed-point modular learner"; bit-identical to the C library in firmware/)."""


class CouncilConfig(Config):
    """The council fusing the 8 learners' votes (paper Algorithm 1)."""

    sigma: float = Field(2.0, gt=0.0)
    """Standard deviation of the Gaussian given to each vote (Algorithm 1: 2)."""
    sigma_unit: Literal["deg", "step"] = "deg"
    """Unit of sigma and of the direction differences: deg (literal) or step (45 deg)."""
    credit: Literal["executed", "vote"] = "vote"
    """Which arm each learner updates: the executed action, or its own vote."""
    clear_vote: Literal["sector", "heading"] = "sector"
    """What a clear sensor's learner recommends, "its own direction": the sensor's own
    direction (sector), or the robot's own heading, i.e. keep going (heading)."""
    blocked_weight: Literal["share", "confidence"] = "share"
    """The weight of a blocked sensor's vote: share (the paper: 1, like every vote, so m
    blocked learners hold m/8 of the mass), or confidence (beyond the paper,
    docs/model.md): (8 / m) n / (n + confidence_stages), n the stages the learner has
    seen in its state, so sure learners together outweigh the clear ones and fresh
    learners have no say."""
    confidence_stages: float = Field(20.0, gt=0.0)
    """The stages at which a blocked learner's confidence weight is half its maximum."""


class RLearningConfig(Config):
    """R-learning (Schwartz 1993) over the 256 full boolean states."""

    alpha: float = Field(0.1, gt=0.0, le=1.0)
    """Learning rate of the relative action values (paper: 0.1)."""
    beta: float = Field(0.1, gt=0.0, le=1.0)
    """Learning rate of the average reward rho."""
    epsilon: float = Field(0.1, ge=0.0, le=1.0)
    """Epsilon-greedy exploration while learning (paper: 0.1)."""
    myopic: bool = True
    """True: drop the next-state term max_a' R(s', a') (the paper's 'myopic' version)."""


class QLearningCTConfig(Config):
    """Continuous-time Q-learning over the 256 full boolean states."""

    lam: float = Field(0.01, gt=0.0)
    """lambda in alpha_t = 1 - exp(-lambda * tau), 1/s."""
    discount_rate: float = Field(0.01, ge=0.0)
    """Continuous-time discount: the next state's value is weighted exp(-rate * tau), 1/s."""
    epsilon: float = Field(0.1, ge=0.0, le=1.0)
    """Epsilon-greedy exploration while learning."""


class RobotConfig(Config):
    """Everything the robot core needs besides the arena geometry.

    Besides the four sections shared by every method, it holds one section per
    section a registered method declares (`swarm_rl.registry.sections`: ``ucb``
    and ``council`` of modular, ``r_learning``, ``q_learning_ct``, and those of
    methods registered from outside), validated by the method's own class and
    defaulted when absent; any other key is an error.
    """

    model_config = ConfigDict(**(Config.model_config | {"extra": "allow"}))

    foraging: ForagingConfig = ForagingConfig()
    """The foraging state machine."""
    avoidance: AvoidanceConfig = AvoidanceConfig()
    """Execution of the avoidance actions."""
    method: MethodConfig = MethodConfig()
    """The collision-avoidance method."""
    reward: RewardConfig = RewardConfig()
    """The stage reward."""

    @model_validator(mode="wrap")
    @classmethod
    def _method_sections(cls, data: Any, handler: Any) -> RobotConfig:
        if not isinstance(data, dict):
            return handler(data)
        known = registry.sections()
        errors: list[InitErrorDetails] = []
        core = {key: value for key, value in data.items() if key in cls.model_fields}
        for key, value in data.items():
            if key not in cls.model_fields and key not in known:
                errors.append(InitErrorDetails(type="extra_forbidden", loc=(key,), input=value))
        sections = {}
        for key, section in known.items():
            value = data.get(key, {})
            try:
                given = isinstance(value, section)
                sections[key] = value if given else section.model_validate(value)
            except ValidationError as error:
                errors += [_located(key, detail) for detail in error.errors()]
        if errors:
            raise ValidationError.from_exception_data(cls.__name__, errors)
        return handler(core | sections)


def _located(section: str, detail: Any) -> InitErrorDetails:
    """A section's validation error, its location under the section's key."""
    located = InitErrorDetails(
        type=detail["type"], loc=(section, *detail["loc"]), input=detail["input"]
    )
    if "ctx" in detail:
        located["ctx"] = detail["ctx"]
    return located


def default_config_path() -> Path:
    """The packaged ``robot.yaml``: this checkout's ``config/``, else an installed share/."""
    return packaged_config("robot.yaml")


def load_robot_config(path: str | Path | None = None) -> RobotConfig:
    """Load a `RobotConfig` from `path` (default: `default_config_path`)."""
    return load(RobotConfig, default_config_path() if path is None else path)


SHORTCUTS = {"method": "method.name", "reward": "reward.kind", "arithmetic": "ucb.arithmetic"}
"""The named flags of the controller and the launcher -> the robot setting each sets."""


def add_shortcut_arguments(parser: argparse.ArgumentParser) -> None:
    """A flag per `SHORTCUTS` entry (``--method``, ...), for a program without the
    ``--robot.KEY`` flags (the controller, whose settings are ROS parameters)."""
    for flag, key in SHORTCUTS.items():
        parser.add_argument(f"--{flag}", help=f"sets robot.{key} (default: robot.yaml's)")


def add_robot_arguments(parser: argparse.ArgumentParser) -> None:
    """A ``--robot.KEY`` flag per robot setting, generated from the configuration tree."""
    add_arguments(parser, load_robot_config(), "robot.")


def robot_overrides(namespace: argparse.Namespace) -> dict[str, Any]:
    """The robot settings given on the command line: ``--robot.KEY`` flags and `SHORTCUTS`.

    A shortcut and the ``--robot.KEY`` flag it stands for that disagree are an error.
    """
    given = overrides_from_arguments(namespace, "robot.")
    for flag, key in SHORTCUTS.items():
        value = getattr(namespace, flag, None)
        if value is None:
            continue
        if key in given and given[key] != value:
            raise ConfigError(
                f"--{flag} {value} and --robot.{key} {given[key]} disagree; give one of them"
            )
        given[key] = value
    return given
