"""Settings of the ROS layer itself (``config/ros.yaml``): lockstep, rates, start-up.

The world's and the robot's settings stay in their own files
(``world.yaml``, ``robot.yaml``); these are only about running them as ROS
nodes. Like every other setting they are ROS parameters too
(`swarm_contracts.ros.params`), under the prefixes ``arena.`` and ``controller.``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from swarm_contracts.configio import Config, load, packaged_config

Seconds = Annotated[float, Field(gt=0)]


class ArenaNodeConfig(Config):
    """How the arena node runs the world (the ``arena`` section)."""

    mode: Literal["lockstep", "realtime"] = "lockstep"
    """lockstep: step when every present robot answered; realtime: tick every dt of wall time."""
    command_timeout: Seconds = 5.0
    """Wall seconds a robot may take to answer a tick before it gets a zero command.

    Keep it above 3 s, Fast DDS's heartbeat period: a lost sample of a
    reliable topic is repaired only after the writer's next heartbeat."""
    resend_period: Seconds = 0.5
    """Wall seconds after which an unanswered observation is published again (lockstep)."""
    startup_timeout: Seconds = 120.0
    """Wall seconds without progress at start-up before the arena gives up naming what is missing.

    Each controller (or recorder) newly announced and matched restarts it, so
    a slow start of many processes is waited for however long it takes."""
    duration: Annotated[float, Field(ge=0)] = 0.0
    """Simulated seconds to run, then stop; 0 runs until stopped."""
    marker_period: Seconds = 1.0
    """Simulated seconds between /world/markers messages."""
    status_period: Seconds = 1.0
    """Simulated seconds between /world/status messages."""
    standard_topics: bool = True
    """Publish the standard interfaces too: robot_<i>/scan and robot_<i>/odom, /tf,
    /tf_static, /diagnostics, and (realtime) take robot_<i>/cmd_vel; docs/ros.md."""
    wait_for_controllers: bool = True
    """Start only when every robot's controller announced itself (false: at once;
    robots without one stand still until a command or a cmd_vel arrives)."""
    recorders: Annotated[int, Field(ge=0)] = 0
    """Recorders to wait for at start-up (each announces itself on /swarm/recorder).

    While the run goes on, one that dies without withdrawing itself stops it
    (exit status 3); see docs/ros.md, "Recorder death"."""


class ControllerNodeConfig(Config):
    """How a controller node runs its robot (the ``controller`` section)."""

    policy_in: str = ""
    """Learner state file to load at start ('' = start fresh)."""
    policy_out: str = ""
    """Learner state file to save at exit and every save_period ('' = never save)."""
    save_period: Annotated[float, Field(ge=0)] = 60.0
    """Simulated seconds between saves of policy_out; 0 saves only at exit."""
    learning: bool = True
    """Learning on (tables updated after each stage) or off (greedy, frozen)."""
    core: Literal["auto", "compiled", "python"] = "auto"
    """The robot core's implementation: auto (compiled where numba is, else numpy),
    compiled, or python (numpy only: no numba loaded, less memory, slower)."""


class RosFile(Config):
    """The whole ``ros.yaml``."""

    arena: ArenaNodeConfig = ArenaNodeConfig()
    controller: ControllerNodeConfig = ControllerNodeConfig()


def default_config_path() -> Path:
    """``config/ros.yaml`` of this checkout, else of the installed share directory."""
    return packaged_config("ros.yaml")


def load_ros_config(path: str | os.PathLike[str] | None = None) -> RosFile:
    """Load ``ros.yaml`` from `path` (default: `default_config_path`)."""
    return load(RosFile, default_config_path() if path is None else path)
