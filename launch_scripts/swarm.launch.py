# ruff: noqa: N999  (ROS launch files are named <name>.launch.py)
"""ROS 2 launch file for a real install, mirroring ``python -m launch_scripts.swarm``.

``ros2 launch swarm_rl swarm.launch.py robots:=16 method:=modular duration:=180 out:=runs/demo``

Starts the recorder, one controller per robot (namespace ``/robot_<i>``) and
the arena, which stops after ``duration`` simulated seconds (then stop the
launch with Ctrl-C; the recorder closes its bag on SIGINT). Needs launch and
launch_ros, which the development machines cannot install: there
``test/test_ros_launch_file.py`` runs the nodes this file describes, without
launch itself.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

ARGUMENTS = {
    "robots": ("16", "number of robots"),
    "method": ("modular", "collision-avoidance method (robot.method.name)"),
    "duration": ("180", "simulated seconds; 0 runs until stopped"),
    "seed": ("0", "root seed"),
    "arena": ("arena1", "arena name in world.yaml"),
    "out": ("runs/launch/bag", "bag directory (must not exist)"),
}


def _nodes(context):
    value = {name: LaunchConfiguration(name).perform(context) for name in ARGUMENTS}
    robots, seed = int(value["robots"]), int(value["seed"])
    common = ["--seed", str(seed), "--arena", value["arena"]]
    nodes = [
        Node(package="swarm_rl", executable="recorder", name="recorder", output="screen",
             arguments=["--out", value["out"], "--robots", str(robots)]),
        Node(package="sim_world", executable="arena", name="arena", output="screen",
             arguments=[*common, "--robots", str(robots), "--duration", value["duration"]],
             parameters=[{"arena.recorders": 1}]),
    ]  # fmt: skip
    for robot in range(robots):
        nodes.append(Node(
            package="swarm_rl", executable="controller", name="controller",
            namespace=f"robot_{robot}", output="log",
            arguments=[*common, "--method", value["method"]],
        ))  # fmt: skip
    return nodes


def generate_launch_description() -> LaunchDescription:
    """The launch description (see the module docstring)."""
    declared = [
        DeclareLaunchArgument(name, default_value=default, description=text)
        for name, (default, text) in ARGUMENTS.items()
    ]
    return LaunchDescription([*declared, OpaqueFunction(function=_nodes)])
