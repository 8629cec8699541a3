"""The arena node: the world core behind ROS 2 topics, one tick at a time.

``ros2 run sim_world arena --robots 16 [--arena arena1] [--seed 0]``

Every world setting is a read-only ROS parameter ``world.<key>`` and every
setting of the node a parameter ``arena.<key>`` (generated from the
configuration classes by `swarm_contracts.ros.params`); set them with ``-p`` or a
``--params-file``. Topics, QoS and the lockstep protocol: docs/ros.md,
`sim_world.ros.lockstep` (the rules per robot) and `sim_world.ros.lockstep_run`
(the run loop, a plain object this node drives).

Per tick k the node publishes, in this order: ``/clock`` (time k * dt), every
robot's observation, then waits for the commands (lockstep) or for the next
tick of the wall clock (realtime); it steps the world and publishes
``/world/events`` for tick k; ``/world/markers`` and ``/world/status`` at
their slower periods. What happens when is `LockstepRun`'s decision; the node
owns the rclpy objects, forwards the commands and publishes what it is asked.
"""

from __future__ import annotations

import functools
import json
import logging
import time
from pathlib import Path
from typing import Any

from geometry_msgs.msg import Twist
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String
from swarm_msgs.msg import RobotCommand, RobotObservation, WorldEvents
from visualization_msgs.msg import MarkerArray

from sim_world.config import WorldConfig, check_geometry, load_world_config
from sim_world.placement import PlacementError
from sim_world.ros.conversions import (
    CommandLimits,
    ScanGeometry,
    events_message,
)
from sim_world.ros.handshake import ArenaHandshake, StartupError
from sim_world.ros.lockstep_run import DUPLICATED, RECORDER_LOST, LockstepRun, SteppedTick
from sim_world.ros.markers import ArenaMarkers
from sim_world.ros.observation_cdr import ObservationBytes
from sim_world.ros.standard import StandardTopics
from swarm_contracts.configio import ConfigError, with_overrides
from swarm_contracts.ros import params, runtime, topics
from swarm_contracts.ros.settings import ArenaNodeConfig, load_ros_config
from swarm_contracts.ros.stamps import stamp

log = logging.getLogger("arena")
RECORDER_LOST_STATUS = 3  # the arena's exit status when a recorder died during the run

__all__ = ["ArenaNode", "StartupError", "main"]


class ArenaNode(Node):
    """The rclpy side of the arena: publishers, subscriptions, the handshake.

    `config` (the world) and `settings` (the node) are the defaults of the
    ``world.*`` and ``arena.*`` parameters, `robots` and `seed` those of
    ``robots`` and ``seed``; the node builds its `sim_world.World` from the
    effective values. The run itself is `lockstep` (a
    `sim_world.ros.lockstep_run.LockstepRun`), which this node serves as its
    transport: it forwards the commands to it and publishes what it asks.
    """

    def __init__(self, config: WorldConfig, settings: ArenaNodeConfig, robots: int, seed: int):
        super().__init__("arena")
        # Parameters first: the values given with -p or --params-file override
        # the YAML files' (and the command line's, for robots and seed).
        self.config = params.configure(self, config, "world.")
        # as a file or a launcher flag is (issue 25: a base at (99, 99) passed here)
        check_geometry(self.config, "ROS parameters")
        self.settings = params.configure(self, settings, "arena.")
        self.robots = params.scalar(self, "robots", robots, "Robots in the world, ids 0..N-1.", 1)
        self.seed = params.scalar(self, "seed", seed, "Root seed of the run.", 0)
        config, settings = self.config, self.settings
        self.world = build_world(config, self.robots)
        robots = self.robots
        self.geometry = ScanGeometry(config.sensor.range_min, config.sensor.range_max)
        self.clock_pub = self.create_publisher(Clock, topics.CLOCK, topics.CLOCK_QOS)
        self.events_pub = self.create_publisher(WorldEvents, topics.EVENTS, topics.LOCKSTEP)
        self.markers_pub = self.create_publisher(MarkerArray, topics.MARKERS, topics.LATCHED)
        self.status_pub = self.create_publisher(String, topics.STATUS, topics.LATCHED)
        self.obs_pubs = [
            self.create_publisher(
                RobotObservation, topics.robot_topic(i, topics.OBSERVATION), topics.LOCKSTEP
            )
            for i in range(robots)
        ]
        self.command_topics = [topics.robot_topic(i, topics.COMMAND) for i in range(robots)]
        self.command_subs = [
            self.create_subscription(
                RobotCommand, name, functools.partial(self._on_command, i), topics.LOCKSTEP
            )
            for i, name in enumerate(self.command_topics)
        ]
        self.standard = StandardTopics(self, config, robots) if settings.standard_topics else None
        if self.standard is not None and settings.mode == "realtime":
            self.twist_subs = [
                self.create_subscription(
                    Twist,
                    topics.robot_topic(i, topics.CMD_VEL),
                    functools.partial(self._on_twist, i),
                    topics.COMMAND_INPUT,
                )
                for i in range(robots)
            ]
        self.handshake = ArenaHandshake(self, settings.recorders)
        # Every robot's observation as CDR bytes, patched every tick (observation_cdr).
        self.observations = ObservationBytes(robots, self.geometry)
        self.markers = ArenaMarkers(self.config, robots)
        self.spinner: Any = None  # the executor `run` spins
        self.lockstep = LockstepRun(
            self.world, settings, self, robots=robots, seed=self.seed, dt=config.dt,
            limits=CommandLimits(config.robot.max_linear, config.robot.max_angular),
            run_id=self.handshake.run,
        )  # fmt: skip

    def _on_command(self, robot: int, msg: RobotCommand) -> None:
        self.lockstep.offer(robot, msg, self.handshake.standing(robot, msg.sender))

    def _on_twist(self, robot: int, msg: Twist) -> None:
        self.lockstep.offer_twist(robot, msg.linear.x, msg.angular.z)

    # ---- the run ---------------------------------------------------------------
    def run(self, executor: Any, stop: runtime.StopFlag) -> dict[str, Any]:
        """Wait for the controllers (`sim_world.ros.handshake`), then run until `stop`.

        StartupError on a refused announcement or after arena.startup_timeout.
        Returns the run's summary (`LockstepRun.run`).
        """
        self.spinner = executor
        self.handshake.wait(executor, stop, self.settings.startup_timeout)
        return self.lockstep.run(stop)

    # ---- the transport of `lockstep` (sim_world.ros.lockstep_run.Transport) ----
    def now(self) -> float:
        """Wall time, s (monotonic)."""
        return time.monotonic()

    def spin(self, timeout: float) -> None:
        """Handle at most one callback, waiting at most `timeout` s."""
        self.spinner.spin_once(timeout_sec=timeout)

    def publish_observations(self, observation: Any) -> None:
        """Publish /clock and every robot's observation of `observation`'s tick."""
        clock = Clock()
        clock.clock = stamp(float(observation.time))
        self.clock_pub.publish(clock)
        for pub, data in zip(self.obs_pubs, self.observations.fill(observation), strict=True):
            pub.publish(data)

    def resend(self, robot: int) -> None:
        """Publish robot `robot`'s observation of the current tick again."""
        self.obs_pubs[robot].publish(self.observations.last[robot])

    def publish_standard(self, observation: Any) -> None:
        """The standard topics of `observation`'s tick (when they are on)."""
        if self.standard is not None:
            self.standard.publish(observation)

    def publish_events(self, stepped: SteppedTick) -> None:
        """/world/events of a stepped tick."""
        msg = events_message(stepped.events, stepped.tick, stepped.end, stepped.delivered_total)
        self.events_pub.publish(msg)

    def publish_markers(self, stepped: SteppedTick) -> None:
        """/world/markers after a stepped tick, when anyone listens (RViz, a recorder)."""
        if not self.markers_pub.get_subscription_count():
            return  # latched: a reader that comes later gets the next ones
        pose, pucks = stepped.observation.pose, self.world.pucks
        self.markers_pub.publish(self.markers.update(stepped.end, pose, stepped.led, pucks))

    def publish_status(self, status: dict[str, Any], sim_time: float) -> None:
        """The counters on /world/status (JSON) and /diagnostics."""
        self.status_pub.publish(String(data=json.dumps(status, sort_keys=True)))
        if self.standard is not None:
            self.standard.publish_diagnostics(status, sim_time)

    def recorder_lost(self, now: float) -> str:
        """A one-line reason when a recorder the run needs has died ('' otherwise)."""
        return self.handshake.recorder_lost(now)


def _ranges(ids: list[int]) -> str:
    return ", ".join(str(i) for i in ids)


def build_world(config: WorldConfig, robots: int) -> Any:
    """The world core for `robots` robots (the one place the node touches its constructor)."""
    from sim_world.backend import make_world

    return make_world(config, robots)


def main(args: list[str] | None = None) -> None:
    """Entry point of ``ros2 run sim_world arena``; exits 2 when the run cannot start."""
    own, _ = runtime.start(args, "arena")
    parser = runtime.parser("arena", "The world simulator node of a swarm run.")
    parser.add_argument("--robots", type=int, default=4, help="robots in the world (default 4)")
    parser.add_argument("--arena", default="arena1", help="arena name in world.yaml")
    parser.add_argument("--seed", type=int, default=0, help="root seed (default 0)")
    parser.add_argument("--world-config", type=Path, help="world.yaml (default: packaged)")
    parser.add_argument("--ros-config", type=Path, help="ros.yaml (default: packaged)")
    parser.add_argument("--mode", choices=("lockstep", "realtime"), help="overrides arena.mode")
    parser.add_argument("--duration", type=float, help="simulated s; overrides arena.duration")
    parser.add_argument("--summary", type=Path, help="write the final counters here (JSON)")
    options = parser.parse_args(own)
    try:
        config = load_world_config(options.world_config, options.arena)
        settings = load_ros_config(options.ros_config).arena
        given = {"mode": options.mode, "duration": options.duration}
        settings = with_overrides(settings, {k: v for k, v in given.items() if v is not None})
    except ConfigError as error:
        parser.exit(2, f"arena: {error}\n")
    stop = runtime.StopFlag().install()
    executor = runtime.make_executor()
    node = None
    try:
        node = ArenaNode(config, settings, options.robots, options.seed)
        executor.add_node(node)
        summary = node.run(executor, stop)
    except (StartupError, ConfigError, PlacementError) as error:
        log.error("%s", error)
        runtime.abort(executor, 2)
    log.info(
        "stopped (%s) after %d ticks, %.1f simulated s: %d pucks delivered; faults %s",
        summary["stopped"],
        summary["ticks"],
        summary["time"],
        summary["delivered_total"],
        summary["faults"] or "none",
    )
    if options.summary:
        try:
            options.summary.write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
        except OSError as error:  # a full disk: one line, the run's status stands
            log.error("cannot write --summary %s: %s", options.summary, error.strerror)
    if summary["stopped"] == DUPLICATED:
        log.error(
            "more than one controller publishes commands for robots %s; each robot id must "
            "run exactly once", _ranges(summary["duplicated"]),
        )  # fmt: skip
        runtime.abort(executor, 2)
    if summary["stopped"] == RECORDER_LOST:
        runtime.abort(executor, RECORDER_LOST_STATUS)
    node.destroy_node()
    runtime.finish(executor)


if __name__ == "__main__":
    main()
