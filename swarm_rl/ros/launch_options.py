"""The options of a whole swarm's launch, one list: the launcher's flags and the launch file's
arguments are both made from `OPTIONS`.

``python -m launch_scripts.swarm`` turns each `Option` into an argparse flag
(`add_to`); ``launch_scripts/swarm.launch.py`` into a ``DeclareLaunchArgument``
of the same name, dashes as underscores (`launch_arguments`). A switch is
``name:=true`` in the launch file, one that turns something off is the thing
it turns off (``--no-record`` is ``record:=false``). The shortcuts of robot
settings (``--method``, ``--reward``, ``--arithmetic``) are made from
`swarm_rl.config.SHORTCUTS`. No rclpy, no launch: the launch file imports this
module on a real install, the launcher on any machine.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swarm_rl.config import SHORTCUTS

__all__ = ["OPTIONS", "Option", "add_to", "controller_flags", "groups", "launch_arguments"]


@dataclass(frozen=True)
class Option:
    """One option of the launch: a launcher flag and (unless `launch` is False) a launch
    argument."""

    name: str
    """The launch argument's name; the launcher's flag is ``--name`` with dashes."""
    help: str
    default: Any = None
    """The launcher's default (None: not given)."""
    type: Any = str
    choices: tuple[str, ...] | None = None
    switch: bool = False
    """A flag without a value (argparse's store_true)."""
    turns_off: str = ""
    """For a switch that turns something off, the launch argument's name (no_record: record,
    default true)."""
    group: str = ""
    """Options of one group exclude each other."""
    required: bool = False
    """Required by the launcher (the launch file makes a default instead)."""
    launcher: bool = True
    """False: a launch argument only."""
    launch: bool = True
    """False: a launcher flag only."""
    launch_default: str | None = None
    """The launch argument's default when it is not the launcher's."""
    launch_help: str = ""
    """The launch argument's description when it is not `help`."""

    @property
    def flag(self) -> str:
        """The launcher's flag: ``--per-process``."""
        return "--" + self.name.replace("_", "-")

    @property
    def argument(self) -> str:
        """The launch argument's name: ``per_process``, ``record`` for ``--no-record``."""
        return self.turns_off or self.name

    def declared_default(self) -> str:
        """The launch argument's default, as launch takes it (text)."""
        if self.launch_default is not None:
            return self.launch_default
        if self.switch:
            return "true" if self.turns_off else "false"
        if self.default is None:
            return ""
        return format(self.default, "g") if isinstance(self.default, float) else str(self.default)


def _shortcuts() -> list[Option]:
    """``--method``, ``--reward``, ``--arithmetic``: from `SHORTCUTS`, the one table of them."""
    return [
        Option(
            flag,
            f"sets robot.{key} (shortcut for --robot.{key}; default: robot.yaml's)",
            launch_default="modular" if flag == "method" else None,
        )
        for flag, key in SHORTCUTS.items()
    ]


OPTIONS: tuple[Option, ...] = (
    Option("robots", "number of robots", 16, int),
    *_shortcuts(),
    Option("arena", "arena name in world.yaml", "arena1"),
    Option("seed", "root seed", 0, int),
    Option("duration", "simulated seconds", 180.0, float),
    Option(
        "out",
        "run directory (must be new or empty)",
        type=Path,
        required=True,
        launch_help="run directory ('' = runs/launch-<date>-<time>)",
    ),
    Option("mode", "lockstep or realtime", "lockstep", choices=("lockstep", "realtime")),
    Option("learning", "on or off", "on", choices=("on", "off")),
    Option("hosted", "all robots in one controller process", switch=True, group="hosting"),
    Option("per_process", "robots per controller process", 1, int, group="hosting"),
    Option("policy_in", "learner state per robot to load, {robot} = id"),
    Option("policy_out", "learner state per robot to save, {robot} = id"),
    Option("no_record", "run without the recorder", switch=True, turns_off="record"),
    Option(
        "bag_time",
        "bag log times: simulated or wall receive time",
        "sim",
        choices=("sim", "receive"),
    ),
    Option(
        "no_standard",
        "no scan, odom, /tf, /diagnostics, cmd_vel (standard_topics)",
        switch=True,
        turns_off="standard",
    ),
    Option("startup_timeout", "wall seconds without progress at start-up", 120.0, float),
    Option(
        "allow_network",
        "run DDS un-isolated (launch never isolates it)",
        switch=True,
        launch=False,
    ),
    Option("quiet", "the arena's log to its log file only, not the screen", switch=True),
    Option("params_file", "ROS parameters file for every node ('' = none)", launcher=False),
)
"""Every option, in the order ``--help`` lists them."""


def add_to(parser: argparse.ArgumentParser) -> None:
    """The launcher's flags: one per `OPTIONS` entry (mutually exclusive within a group)."""
    groups: dict[str, Any] = {}
    for option in OPTIONS:
        if not option.launcher:
            continue
        where = parser
        if option.group:
            if option.group not in groups:
                groups[option.group] = parser.add_mutually_exclusive_group()
            where = groups[option.group]
        shown = "" if option.default is None else f" (default {option.declared_default()})"
        if option.switch:
            where.add_argument(option.flag, action="store_true", help=option.help)
            continue
        where.add_argument(
            option.flag,
            type=option.type,
            default=option.default,
            choices=option.choices,
            required=option.required,
            help=option.help + shown,
        )


def launch_arguments() -> dict[str, tuple[str, str]]:
    """The launch file's arguments: name -> (default, description)."""
    return {
        option.argument: (option.declared_default(), option.launch_help or option.help)
        for option in OPTIONS
        if option.launch
    }


def groups(robots: int, per_process: int) -> list[list[int]]:
    """Robot ids split into controller processes of `per_process` each (the last may be
    smaller)."""
    ids = list(range(robots))
    return [ids[i : i + per_process] for i in range(0, robots, per_process)]


def controller_flags(values: dict[str, Any]) -> list[str]:
    """The flags every controller process of a launch gets (besides its ``--seed`` and
    ``--robots``), from the launch's `values` by option name ('' or None: not given).

    ``--method`` always (the launch's default, modular, when not given), then
    ``--learning``, then the other shortcuts and the policy files that are given.
    """
    method = values.get("method") or _BY_NAME["method"].launch_default
    flags = ["--method", method, "--learning", values["learning"]]
    for name in (*(flag for flag in SHORTCUTS if flag != "method"), "policy_in", "policy_out"):
        if values.get(name):
            flags += [_BY_NAME[name].flag, values[name]]
    return flags


_BY_NAME = {option.name: option for option in OPTIONS}
