"""The arena node: the world core behind ROS 2 topics, one tick at a time.

``ros2 run sim_world arena --robots 16 [--arena arena1] [--seed 0]``

Every world setting is a read-only ROS parameter ``world.<key>`` and every
setting of the node a parameter ``arena.<key>`` (generated from the
configuration classes by `swarm_contracts.ros.params`); set them with ``-p`` or a
``--params-file``. Topics, QoS and the lockstep protocol: docs/ros.md and
`sim_world.ros.lockstep`.

Per tick k the node publishes, in this order: ``/clock`` (time k * dt), every
robot's observation, then waits for the commands (lockstep) or for the next
tick of the wall clock (realtime); it steps the world and publishes
``/world/events`` for tick k; ``/world/markers`` and ``/world/status`` at
their slower periods.
"""

from __future__ import annotations

import functools
import json
import logging
import time
from pathlib import Path
from typing import Any

import numpy as np
from geometry_msgs.msg import Twist
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String
from swarm_msgs.msg import RobotCommand, RobotObservation, WorldEvents
from visualization_msgs.msg import MarkerArray

from sim_world.config import WorldConfig, load_world_config
from sim_world.placement import PlacementError
from sim_world.ros.conversions import (
    CommandLimits,
    ScanGeometry,
    empty_observation,
    events_message,
)
from sim_world.ros.conversions import observation_message as to_message
from sim_world.ros.handshake import ArenaHandshake, StartupError
from sim_world.ros.lockstep import CommandCollector
from sim_world.ros.markers import ArenaMarkers
from sim_world.ros.standard import StandardTopics
from swarm_contracts.configio import ConfigError, with_overrides
from swarm_contracts.ros import params, runtime, topics
from swarm_contracts.ros.settings import ArenaNodeConfig, load_ros_config
from swarm_contracts.ros.stamps import stamp
from swarm_contracts.types import Command

log = logging.getLogger("arena")
DUPLICATED = "duplicate controller"  # the stop reason when a robot has two controllers
RECORDER_LOST = "recorder lost"  # the stop reason when a recorder died during the run
RECORDER_LOST_STATUS = 3  # the arena's exit status then
NO_SENDER = "no_sender"  # a command with sender 0: dropped, counted
REFUSED = "refused_sender"  # a command from a sender whose announcement was refused

__all__ = ["ArenaNode", "StartupError", "main"]


class ArenaNode(Node):
    """Publishes observations, takes commands, steps the world; see the module docstring.

    `config` (the world) and `settings` (the node) are the defaults of the
    ``world.*`` and ``arena.*`` parameters, `robots` and `seed` those of
    ``robots`` and ``seed``; the node builds its `sim_world.World` from the
    effective values.
    """

    def __init__(self, config: WorldConfig, settings: ArenaNodeConfig, robots: int, seed: int):
        super().__init__("arena")
        # Parameters first: the values given with -p or --params-file override
        # the YAML files' (and the command line's, for robots and seed).
        self.config = params.configure(self, config, "world.")
        self.settings = params.configure(self, settings, "arena.")
        self.robots = params.scalar(self, "robots", robots, "Robots in the world, ids 0..N-1.", 1)
        self.seed = params.scalar(self, "seed", seed, "Root seed of the run.", 0)
        config, settings = self.config, self.settings
        self.world = build_world(config, self.robots)
        robots = self.robots
        self.geometry = ScanGeometry(config.sensor.range_min, config.sensor.range_max)
        limits = CommandLimits(config.robot.max_linear, config.robot.max_angular)
        self.collector = CommandCollector(
            robots,
            limits,
            timeout=settings.command_timeout,
            resend=settings.resend_period,
            realtime=settings.mode == "realtime",
        )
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
        self.delivered_total = 0
        self.ticks = 0
        # One message per robot, refilled every tick (publish copies it out).
        self.messages = [empty_observation(i, self.geometry) for i in range(robots)]
        self.markers = ArenaMarkers(self.config, robots)
        self.next_markers = 0.0
        self.next_status = 0.0
        self.next_progress = 0.0
        self.started = time.monotonic()

    def _on_command(self, robot: int, msg: RobotCommand) -> None:
        if not msg.sender:  # the protocol requires it: without it duplicates go unseen
            self.collector.count(robot, NO_SENDER)
        elif self.handshake.refused(msg.sender):
            self.collector.count(robot, REFUSED)
        else:
            self.collector.offer(robot, msg, time.monotonic(), msg.sender)

    def _on_twist(self, robot: int, msg: Twist) -> None:
        self.collector.offer_twist(robot, msg.linear.x, msg.angular.z, time.monotonic())

    # ---- start-up --------------------------------------------------------------
    def wait_for_controllers(self, executor: Any, stop: runtime.StopFlag) -> None:
        """Spin until every controller (and recorder) announced itself and is matched.

        StartupError on a refused announcement or after arena.startup_timeout;
        see `sim_world.ros.handshake`.
        """
        self.handshake.wait(executor, stop, self.settings.startup_timeout)

    # ---- ticking ---------------------------------------------------------------
    def publish_observation(self, observation: Any) -> None:
        """Publish /clock and every robot's observation of `observation`'s tick."""
        clock = Clock()
        clock.clock = stamp(float(observation.time))
        self.clock_pub.publish(clock)
        for i, (pub, msg) in enumerate(zip(self.obs_pubs, self.messages, strict=True)):
            pub.publish(to_message(observation, i, i, self.geometry, msg))
        self.collector.begin(int(observation.tick), time.monotonic())

    def collect(self, executor: Any, stop: runtime.StopFlag, tick_end: float | None) -> None:
        """Spin until the commands of the current tick are in (or, realtime, until `tick_end`)."""
        while not stop:
            now = time.monotonic()
            if tick_end is not None:
                if now >= tick_end:
                    return
                executor.spin_once(timeout_sec=tick_end - now)
                continue
            if self.collector.ready(now):
                if self.collector.awaiting():
                    # Time is up, but the arena may itself have been held up
                    # (a publish that blocked, a busy machine): answers already
                    # queued for it came in time and are no timeout.
                    self.drain(executor)
                if self.collector.absent():
                    # Nobody to wait for means no spin below: take in what absent
                    # robots sent, or a swarm whose every controller once stalled
                    # would never hear them again.
                    executor.spin_once(timeout_sec=0.0)
                return
            for robot in self.collector.to_resend(now):
                self.obs_pubs[robot].publish(self.messages[robot])
            executor.spin_once(timeout_sec=max(self.collector.next_deadline(now), 1e-3))

    def drain(self, executor: Any) -> None:
        """Take in the commands already queued, until none is awaited (a bounded number)."""
        for _ in range(2 * self.collector.robots + 2):
            if not self.collector.awaiting():
                return
            executor.spin_once(timeout_sec=0.0)

    def advance(self, observation: Any) -> tuple[Any, Any]:
        """Step the world with the tick's commands.

        Returns the new observation and the tick's events; `report` publishes
        them later, after the next observations went out, so that the
        controllers compute while the arena writes its reports.
        """
        linear, angular, led = self.collector.take(time.monotonic())
        new, events = self.world.step(Command(linear, angular, led))
        self.delivered_total += int(np.count_nonzero(events.delivered))
        self.ticks += 1
        return new, (int(observation.tick), events, new, led, self.delivered_total)

    def report(self, pending: tuple[Any, ...] | None) -> None:
        """Publish a stepped tick's events, and markers and status when they are due."""
        if pending is None:
            return
        tick, events, new, led, delivered = pending
        end = float(new.time)
        self.events_pub.publish(events_message(events, tick, end, delivered))
        if end >= self.next_markers:
            self.next_markers = end + self.settings.marker_period
            self.markers_pub.publish(self.markers.update(end, new.pose, led, self.world.pucks))
        if end >= self.next_progress:
            self.log_progress(end)
        if end >= self.next_status:
            self.next_status = end + self.settings.status_period
            self.publish_status(end, final=False)

    def log_progress(self, end: float) -> None:
        """Log how far the run is (every tenth of the duration, or every simulated minute)."""
        duration = self.settings.duration
        self.next_progress = end + (duration / 10 if duration else 60.0)
        rate = self.ticks / max(time.monotonic() - self.started, 1e-9) * self.config.dt
        of = f" of {duration:g}" if duration else ""
        log.info("t = %.0f%s s simulated (%.1fx real time), %d pucks delivered%s", end, of,
                 rate, self.delivered_total, f", absent: {self.collector.absent()}"
                 if self.collector.absent() else "")  # fmt: skip

    def status(self, sim_time: float) -> dict[str, Any]:
        """Counters of the run so far, as published on /world/status."""
        return {
            "time": sim_time,
            "ticks": self.ticks,
            "robots": self.robots,
            "mode": self.settings.mode,
            "delivered_total": self.delivered_total,
            "absent": self.collector.absent(),
            "faults": self.collector.totals(),
            "faults_per_robot": self.collector.per_robot(),
            "duplicated": sorted(self.collector.duplicated),
            "run": f"{self.handshake.run:016x}",
        }

    def publish_status(self, sim_time: float, final: bool) -> None:
        """Publish the counters on /world/status (JSON) and /diagnostics (`final`: the last)."""
        status = self.status(sim_time) | {"final": final}
        self.status_pub.publish(String(data=json.dumps(status, sort_keys=True)))
        if self.standard is not None:
            self.standard.publish_diagnostics(status, sim_time)

    def run(self, executor: Any, stop: runtime.StopFlag) -> dict[str, Any]:
        """Reset the world with the seed and tick until `stop` or the configured duration."""
        self.wait_for_controllers(executor, stop)
        observation, _ = self.world.reset(seed=self.seed)
        if self.settings.wait_for_controllers:
            log.info("all %d controllers announced and matched; running (%s)", self.robots,
                     self.settings.mode)  # fmt: skip
        else:
            log.info("running (%s) without waiting for controllers (arena.wait_for_controllers "
                     "is false)", self.settings.mode)  # fmt: skip
        realtime = self.settings.mode == "realtime"
        period, started = self.config.dt, time.monotonic()
        self.started = started
        self.next_progress = (self.settings.duration or 600.0) / 10
        duration = self.settings.duration
        pending = None
        while not stop:
            if duration and float(observation.time) >= duration - 1e-9:
                stop.set("duration reached")
                break
            self.publish_observation(observation)
            self.report(pending)  # the previous tick's, while the robots think
            pending = None
            if self.standard is not None:
                self.standard.publish(observation)
            tick_end = started + (self.ticks + 1) * period if realtime else None
            self.collect(executor, stop, tick_end)
            if self.collector.duplicated:
                stop.set(DUPLICATED)
            if lost := self.handshake.recorder_lost(time.monotonic()):
                log.error("%s", lost)
                stop.set(RECORDER_LOST)
            if stop:
                break
            observation, pending = self.advance(observation)
        self.report(pending)
        self.publish_status(float(observation.time), final=True)
        summary = self.status(float(observation.time)) | {"stopped": stop.reason}
        summary["wall_seconds"] = time.monotonic() - started
        return summary


def _ranges(ids: list[int]) -> str:
    return ", ".join(str(i) for i in ids)


def build_world(config: WorldConfig, robots: int) -> Any:
    """The world core for `robots` robots (the one place the node touches its constructor)."""
    from sim_world import World

    return World(config, robots)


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
        options.summary.write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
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
