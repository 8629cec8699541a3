"""The arena's run loop as a plain object: what goes out when, and when the world steps.

`LockstepRun` holds every decision of the arena's run (docs/ros.md,
"Lockstep protocol"; the rules per robot are `sim_world.ros.lockstep`'s
`CommandCollector`, which it owns): when a tick's observations go out, when
the world may step (every present robot answered, or time is up; realtime:
the tick's wall-clock end), which observations go out again, when the run
ends (its duration, two controllers for one robot, a lost recorder, a stop
signal), and the counters of ``/world/status`` with the schedule of the
markers, the status and the progress log.

It touches DDS only through a `Transport`: the arena node is one (rclpy
publishers, its executor's ``spin_once``, the monotonic clock), a test's fake
is another (a fake clock, commands delivered on a schedule), so the protocol
is tested without DDS (test/ros/test_ros_lockstep_run.py). No rclpy here.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from sim_world.ros import roster
from sim_world.ros.conversions import CommandLimits
from sim_world.ros.lockstep import CommandCollector
from swarm_contracts.ros.settings import ArenaNodeConfig
from swarm_contracts.types import Command

log = logging.getLogger("arena")
DUPLICATED = "duplicate controller"  # the stop reason when a robot has two controllers
RECORDER_LOST = "recorder lost"  # the stop reason when a recorder died during the run
DURATION = "duration reached"  # the stop reason at the end of arena.duration
NO_SENDER = "no_sender"  # a command with sender 0: dropped, counted
REFUSED = roster.REFUSED  # a command from a sender whose announcement was refused
UNANNOUNCED = roster.UNANNOUNCED  # from a sender never announced for that robot


class Transport(Protocol):
    """What `LockstepRun` needs of the outside world (the arena node, or a test's fake)."""

    def now(self) -> float:
        """Wall time, s (monotonic)."""

    def spin(self, timeout: float) -> None:
        """Handle at most one incoming message, waiting at most `timeout` s for one."""

    def publish_observations(self, observation: Any) -> None:
        """Publish ``/clock`` and every robot's observation of `observation`'s tick."""

    def resend(self, robot: int) -> None:
        """Publish robot `robot`'s observation of the current tick again."""

    def publish_standard(self, observation: Any) -> None:
        """Publish the standard topics (scan, odom, tf) of `observation`'s tick."""

    def publish_events(self, stepped: SteppedTick) -> None:
        """Publish ``/world/events`` of a stepped tick."""

    def publish_markers(self, stepped: SteppedTick) -> None:
        """Publish ``/world/markers`` after a stepped tick."""

    def publish_status(self, status: dict[str, Any], sim_time: float) -> None:
        """Publish the counters (``/world/status``, ``/diagnostics``) at `sim_time` s."""

    def recorder_lost(self, now: float) -> str:
        """A one-line reason when a recorder the run needs has died ('' otherwise)."""


class StopFlag(Protocol):
    """True once set; `reason` says why (`swarm_contracts.ros.runtime.StopFlag`)."""

    reason: str

    def __bool__(self) -> bool: ...

    def set(self, reason: str) -> None: ...


@dataclass(frozen=True)
class SteppedTick:
    """One step of the world, reported after the next tick's observations went out."""

    tick: int
    """The tick whose commands the world stepped with."""
    events: Any
    """Its `sim_world.Events`."""
    observation: Any
    """The world's new `Observation` (tick + 1)."""
    led: np.ndarray
    """(N,) uint8: the LED states the robots commanded for the tick."""
    delivered_total: int
    """Pucks delivered since the start of the run, this tick's included."""

    @property
    def end(self) -> float:
        """Simulated time at the end of the tick, s."""
        return float(self.observation.time)


class LockstepRun:
    """The run of `world` (a `sim_world.World`) with the node settings `settings`.

    `robots` is N, `seed` the root seed, `dt` the world's tick (s), `limits`
    bound the commands, `run_id` is the handshake's (reported in the status).
    The node feeds it the commands as they arrive (`offer`, `offer_twist`)
    and calls `run` once the controllers are in.
    """

    def __init__(
        self, world: Any, settings: ArenaNodeConfig, transport: Transport, *,
        robots: int, seed: int, dt: float, limits: CommandLimits, run_id: int = 0,
    ) -> None:  # fmt: skip
        self.world, self.settings, self.transport = world, settings, transport
        self.robots, self.seed, self.dt, self.run_id = robots, seed, dt, run_id
        self.realtime = settings.mode == "realtime"
        self.collector = CommandCollector(
            robots, limits, timeout=settings.command_timeout, resend=settings.resend_period,
            realtime=self.realtime,
        )  # fmt: skip
        self.delivered_total = 0
        self.ticks = 0
        self.next_markers = 0.0
        self.next_status = 0.0
        self.next_progress = 0.0
        self.started = transport.now()

    # ---- what comes in ---------------------------------------------------------
    def offer(self, robot: int, msg: Any, standing: str = "") -> None:
        """Take a command message for robot `robot`.

        `standing` is why its sender may not drive the robot ('' when it may:
        `Roster.standing`, refused or unannounced); such commands are counted
        under that name and dropped, so a stray sender can neither drive a
        robot nor pass for its second controller and stop the run.
        """
        if not msg.sender:  # the protocol requires it: without it duplicates go unseen
            self.collector.count(robot, NO_SENDER)
        elif standing:
            self.collector.count(robot, standing)
        else:
            self.collector.offer(robot, msg, self.transport.now(), msg.sender)

    def offer_twist(self, robot: int, linear: float, angular: float) -> None:
        """Take a cmd_vel Twist for robot `robot` (m/s, rad/s; realtime only)."""
        self.collector.offer_twist(robot, linear, angular, self.transport.now())

    # ---- one tick --------------------------------------------------------------
    def publish(self, observation: Any) -> None:
        """Send `observation`'s tick out and start collecting its commands."""
        self.transport.publish_observations(observation)
        self.collector.begin(int(observation.tick), self.transport.now())

    def collect(self, stop: StopFlag, tick_end: float | None) -> None:
        """Spin until the commands of the current tick are in (or, realtime, until `tick_end`)."""
        transport, collector = self.transport, self.collector
        while not stop:
            now = transport.now()
            if tick_end is not None:
                if now >= tick_end:
                    return
                transport.spin(tick_end - now)
                continue
            if collector.ready(now):
                if collector.awaiting():
                    # Time is up, but the arena may itself have been held up
                    # (a publish that blocked, a busy machine): answers already
                    # queued for it came in time and are no timeout.
                    self.drain()
                if collector.absent():
                    # Nobody to wait for means no spin below: take in what absent
                    # robots sent, or a swarm whose every controller once stalled
                    # would never hear them again.
                    transport.spin(0.0)
                return
            for robot in collector.to_resend(now):
                transport.resend(robot)
            transport.spin(max(collector.next_deadline(now), 1e-3))

    def drain(self) -> None:
        """Take in the commands already queued, until none is awaited (a bounded number)."""
        for _ in range(2 * self.collector.robots + 2):
            if not self.collector.awaiting():
                return
            self.transport.spin(0.0)

    def advance(self, observation: Any) -> SteppedTick:
        """Step the world with the tick's commands; `report` publishes the result later.

        Later: after the next observations went out, so that the controllers
        compute while the arena writes its reports.
        """
        linear, angular, led = self.collector.take(self.transport.now())
        new, events = self.world.step(Command(linear, angular, led))
        self.delivered_total += int(np.count_nonzero(events.delivered))
        self.ticks += 1
        return SteppedTick(int(observation.tick), events, new, led, self.delivered_total)

    def report(self, stepped: SteppedTick | None) -> None:
        """Publish a stepped tick's events, and markers and status when they are due."""
        if stepped is None:
            return
        end = stepped.end
        self.transport.publish_events(stepped)
        if end >= self.next_markers:
            self.next_markers = end + self.settings.marker_period
            self.transport.publish_markers(stepped)
        if end >= self.next_progress:
            self.log_progress(end)
        if end >= self.next_status:
            self.next_status = end + self.settings.status_period
            self.publish_status(end, final=False)

    # ---- counters --------------------------------------------------------------
    def log_progress(self, end: float) -> None:
        """Log how far the run is (every tenth of the duration, or every simulated minute)."""
        duration = self.settings.duration
        self.next_progress = end + (duration / 10 if duration else 60.0)
        rate = self.ticks / max(self.transport.now() - self.started, 1e-9) * self.dt
        absent = self.collector.absent()
        of = f" of {duration:g}" if duration else ""
        log.info("t = %.0f%s s simulated (%.1fx real time), %d pucks delivered%s", end, of,
                 rate, self.delivered_total, f", absent: {absent}" if absent else "")  # fmt: skip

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
            "run": f"{self.run_id:016x}",
        }

    def publish_status(self, sim_time: float, final: bool) -> None:
        """Publish the counters (`final`: the last of the run)."""
        self.transport.publish_status(self.status(sim_time) | {"final": final}, sim_time)

    # ---- the run ---------------------------------------------------------------
    def run(self, stop: StopFlag) -> dict[str, Any]:
        """Reset the world with the seed and tick until `stop` or the configured duration.

        Returns the summary: the final counters, ``stopped`` (the reason) and
        ``wall_seconds``.
        """
        observation, _ = self.world.reset(seed=self.seed)
        if self.settings.wait_for_controllers:
            log.info("all %d controllers announced and matched; running (%s)", self.robots,
                     self.settings.mode)  # fmt: skip
        else:
            log.info("running (%s) without waiting for controllers (arena.wait_for_controllers "
                     "is false)", self.settings.mode)  # fmt: skip
        started = self.started = self.transport.now()
        duration = self.settings.duration
        self.next_progress = (duration or 600.0) / 10
        pending = None
        while not stop:
            if duration and float(observation.time) >= duration - 1e-9:
                stop.set(DURATION)
                break
            self.publish(observation)
            self.report(pending)  # the previous tick's, while the robots think
            pending = None
            self.transport.publish_standard(observation)
            tick_end = started + (self.ticks + 1) * self.dt if self.realtime else None
            self.collect(stop, tick_end)
            self.check(stop)
            if stop:
                break
            pending = self.advance(observation)
            observation = pending.observation
        self.report(pending)
        self.publish_status(float(observation.time), final=True)
        summary = self.status(float(observation.time)) | {"stopped": stop.reason}
        summary["wall_seconds"] = self.transport.now() - started
        return summary

    def check(self, stop: StopFlag) -> None:
        """Stop the run for two controllers of one robot, or a recorder that died."""
        if self.collector.duplicated:
            stop.set(DUPLICATED)
        if lost := self.transport.recorder_lost(self.transport.now()):
            log.error("%s", lost)
            stop.set(RECORDER_LOST)
