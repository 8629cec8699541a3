# ruff: noqa: N999  (ROS launch files are named <name>.launch.py)
"""ROS 2 launch file for a real install, mirroring ``python -m launch_scripts.swarm``.

``ros2 launch swarm_rl swarm.launch.py robots:=16 method:=modular duration:=180``

Every option of the launcher is a launch argument of the same name (dashes
as underscores; the flags ``--hosted``, ``--no-record``, ``--no-standard``,
``--quiet`` are ``hosted:=true``, ``record:=false``, ``standard:=false``,
``quiet:=true``): both are made from one list,
`swarm_rl.ros.launch_options.OPTIONS`, as are the controllers' flags
(`controller_flags`). Plus ``params_file:=FILE``, a ROS parameters file handed
to every node (``world.*``, ``arena.*``, ``robot.*``, ``controller.*``
keys). ``out`` defaults to a new ``runs/launch-YYYYmmdd-HHMMSS`` (created at
launch time): the bag goes to ``<out>/bag``, the arena's counters to
``<out>/arena_summary.json``. When the arena finishes (after ``duration``
simulated seconds, or on a fault) the launch shuts down: launch sends
SIGINT to the controllers and the recorder, which closes its bag.

Not mapped: ``--allow-network`` (launch never isolates DDS; keep runs apart
with ``ROS_DOMAIN_ID`` on a real install). Unlike the launcher, the launch
does not print the bag's summary (``python -m swarm_harness.bag summary OUT``).
launch and launch_ros cannot be installed on the development machines:
there ``test/ros/test_ros_launch_file.py`` evaluates this file with stand-ins
for the launch API and runs the nodes it describes, without launch itself.
"""

import os
import time

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, OpaqueFunction, RegisterEventHandler
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from swarm_rl.ros.launch_options import controller_flags, groups, launch_arguments

ARGUMENTS = launch_arguments()
"""name -> (default, description): the launcher's options and defaults, from the one list
(`swarm_rl.ros.launch_options.OPTIONS`)."""


def _true(text: str) -> bool:
    return text.strip().lower() in ("true", "1", "yes", "on")


def _controllers(value: dict, common: list, parameters: list) -> list:
    robots = int(value["robots"])
    per = robots if _true(value["hosted"]) else int(value["per_process"])
    args = [*common, *controller_flags(value)]
    nodes = []
    for ids in groups(robots, per):
        if len(ids) == 1:  # one robot: its namespace gives its id, as `ros2 run` would
            nodes.append(Node(package="swarm_rl", executable="controller", name="controller",
                              namespace=f"robot_{ids[0]}", output="log", arguments=args,
                              parameters=parameters))  # fmt: skip
        else:  # one process hosting several robots' nodes, each in its own namespace
            nodes.append(Node(package="swarm_rl", executable="controller", output="log",
                              arguments=[*args, "--robots", f"{ids[0]}-{ids[-1]}"],
                              parameters=parameters))  # fmt: skip
    return nodes


def _nodes(context):
    value = {name: LaunchConfiguration(name).perform(context) for name in ARGUMENTS}
    out = value["out"] or time.strftime("runs/launch-%Y%m%d-%H%M%S")
    os.makedirs(out, exist_ok=True)
    record = _true(value["record"])
    parameters = [value["params_file"]] if value["params_file"] else []
    common = ["--seed", value["seed"]]
    duration = str(float(value["duration"]))  # as the launcher writes it
    arena = Node(
        package="sim_world", executable="arena", name="arena",
        output="log" if _true(value["quiet"]) else "screen",
        arguments=[*common, "--arena", value["arena"], "--robots", value["robots"],
                   "--duration", duration,
                   "--mode", value["mode"], "--summary", os.path.join(out, "arena_summary.json")],
        parameters=[*parameters, {
            "arena.recorders": 1 if record else 0,
            "arena.startup_timeout": float(value["startup_timeout"]),
            "arena.standard_topics": _true(value["standard"]),
        }],
    )  # fmt: skip
    nodes = []
    if record:
        bag = ["--out", os.path.join(out, "bag"), "--robots", value["robots"]]
        nodes.append(Node(package="swarm_rl", executable="recorder", name="recorder",
                          output="screen", parameters=parameters,
                          arguments=[*bag, "--log-time", value["bag_time"]]))  # fmt: skip
    nodes += _controllers(value, common, parameters)
    nodes.append(arena)
    finished = OnProcessExit(
        target_action=arena,
        on_exit=[EmitEvent(event=Shutdown(reason="the arena finished"))],
    )
    return [*nodes, RegisterEventHandler(finished)]


def generate_launch_description() -> LaunchDescription:
    """The launch description (see the module docstring)."""
    declared = [
        DeclareLaunchArgument(name, default_value=default, description=text)
        for name, (default, text) in ARGUMENTS.items()
    ]
    return LaunchDescription([*declared, OpaqueFunction(function=_nodes)])
