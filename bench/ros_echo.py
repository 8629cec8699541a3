"""A bare rclpy lockstep echo with the swarm's topics, messages and QoS: the ceiling.

``python bench/ros_echo.py world --robots N --ticks T``  and
``python bench/ros_echo.py robots --ids 0-15 [--clock]``

The world publishes one RobotObservation per robot per tick (plus /clock and
a WorldEvents, as the arena does) and waits for every robot's RobotCommand
of that tick; each robot answers at once with a prepared command. No world,
no robot core: what is left is the ROS cost of the arena's protocol. The
world prints one JSON line with the ticks per second.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from swarm_msgs.msg import RobotCommand, RobotObservation, WorldEvents

from swarm_contracts.ros import runtime, topics
from swarm_contracts.ros.stamps import stamp
from swarm_rl.ros.controller import parse_ids


def _observation(robot: int) -> RobotObservation:
    msg = RobotObservation(robot_id=robot)
    msg.scan.ranges = [0.1] * 8
    msg.scan.range_max = 0.255
    msg.neighbour_heading = np.zeros(8, dtype=np.float32)
    msg.header.frame_id = topics.frame_id(robot)
    return msg


class EchoWorld(Node):
    """Publishes a tick's observations, waits for all commands, repeats."""

    def __init__(self, robots: int) -> None:
        super().__init__("echo_world")
        self.robots = robots
        self.msgs = [_observation(i) for i in range(robots)]
        qos = topics.LOCKSTEP
        self.pubs = [
            self.create_publisher(RobotObservation, topics.robot_topic(i, "observation"), qos)
            for i in range(robots)
        ]
        self.clock = self.create_publisher(Clock, topics.CLOCK, topics.CLOCK_QOS)
        self.events = self.create_publisher(WorldEvents, topics.EVENTS, topics.LOCKSTEP)
        self.answered: set[int] = set()
        self.tick = 0
        for i in range(robots):
            self.create_subscription(
                RobotCommand, topics.robot_topic(i, "command"), self._answer, topics.LOCKSTEP
            )

    def _answer(self, msg: RobotCommand) -> None:
        if msg.tick == self.tick:
            self.answered.add(msg.robot_id)

    def matched(self) -> bool:
        """True when every robot's reader and writer are matched."""
        return all(
            p.get_subscription_count() >= 1
            and self.count_publishers(topics.robot_topic(i, "command")) >= 1
            for i, p in enumerate(self.pubs)
        )

    def publish_tick(self) -> None:
        """Send the current tick to every robot."""
        self.answered.clear()
        self.clock.publish(Clock(clock=stamp(self.tick * 0.1)))
        for pub, msg in zip(self.pubs, self.msgs, strict=True):
            msg.tick = self.tick
            pub.publish(msg)


def run_world(robots: int, ticks: int) -> None:
    """Wait for the robots, run `ticks` lockstep ticks, print the rate as JSON."""
    node = EchoWorld(robots)
    executor = runtime.make_executor()
    executor.add_node(node)
    deadline = time.monotonic() + 180
    while not node.matched():
        if time.monotonic() > deadline:
            raise SystemExit("echo world: robots not matched after 180 s")
        executor.spin_once(timeout_sec=0.05)
    end = time.monotonic() + 1.0  # let discovery settle, as the arena does
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)
    start = time.monotonic()
    for tick in range(ticks):
        node.tick = tick
        node.publish_tick()
        while len(node.answered) < robots:
            executor.spin_once(timeout_sec=1.0)
        node.events.publish(WorldEvents(tick=tick))
    wall = time.monotonic() - start
    print(
        json.dumps({"robots": robots, "ticks": ticks, "wall": wall, "ticks_per_s": ticks / wall})
    )


def run_robots(ids: list[int], sim_time: bool) -> None:
    """Echo every observation of the robots `ids` with a command of the same tick.

    `sim_time`: the nodes run with ``use_sim_time`` (each subscribes to /clock).
    """
    stop = runtime.StopFlag().install()
    executor = runtime.make_executor()
    nodes = []
    for robot in ids:
        node = Node(
            "echo_robot",
            namespace=topics.namespace(robot),
            parameter_overrides=[Parameter("use_sim_time", value=sim_time)],
        )
        pub = node.create_publisher(RobotCommand, "command", topics.LOCKSTEP)
        reply = RobotCommand(robot_id=robot, led_state=1)

        def answer(msg: RobotObservation, pub=pub, reply=reply) -> None:
            reply.tick = msg.tick
            pub.publish(reply)

        node.create_subscription(RobotObservation, "observation", answer, topics.LOCKSTEP)
        executor.add_node(node)
        nodes.append(node)
    runtime.spin(executor, stop)
    runtime.finish(executor)


def main() -> None:
    """Entry point (see the module docstring)."""
    own, _ = runtime.start(sys.argv)
    role = own[0]
    if role == "world":
        robots, ticks = int(own[own.index("--robots") + 1]), int(own[own.index("--ticks") + 1])
        run_world(robots, ticks)
        rclpy.shutdown()
    else:
        run_robots(parse_ids(own[own.index("--ids") + 1]), "--clock" in own)


if __name__ == "__main__":
    main()
