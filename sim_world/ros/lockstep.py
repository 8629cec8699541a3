"""The arena's command collector: who answered tick k, what to do with who did not.

Pure bookkeeping (no rclpy), so it is tested without DDS. The arena node
feeds it every command message as it arrives and asks it when the world may
step.

Lockstep protocol (mode ``lockstep``):

1. The arena publishes tick k's observation to every robot and calls `begin(k)`.
2. Each controller answers with a command carrying tick k; `offer` validates
   it (see `conversions.check_command`) and keeps it.
3. The world steps as soon as every *present* robot has answered tick k.
   A present robot that has not answered within ``resend_period`` gets its
   observation again (controllers answer a repeated tick with the command
   they already sent, so this is idempotent); one that has not answered
   within ``command_timeout`` gets a zero command, is counted as a timeout,
   and is marked absent.
4. The world does not wait for absent robots (they get zero commands, counted
   per tick); any command from an absent robot marks it present again, so a
   restarted controller rejoins at the next tick: the world waits for it
   from the next `begin` on, never for the tick it rejoined in (which has
   no deadline left for it; counting that as a timeout would make it
   absent again at once, and a swarm whose controllers all once stalled
   would never be waited for again).
5. Every command carries its controller's random `sender` number: commands
   for one robot from two senders at once put it in `duplicated` (the arena
   then stops the run); a new sender after a pause takes over.

Mode ``realtime``: the world ticks on a wall-clock timer whatever arrives;
each robot's newest valid command (for the current tick or an earlier one)
is used until it is older than ``command_timeout``, then a zero command.
A ``geometry_msgs/Twist`` on ``/robot_<i>/cmd_vel`` (`offer_twist`: a
teleop or any stock controller) takes precedence over the robot's lockstep
command while it is not older than ``command_timeout``; the LED state stays
the controller's (off without one).
"""

from __future__ import annotations

import logging
from collections import Counter
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from sim_world.ros.conversions import DROP_WRONG_TICK, CheckedCommand, CommandLimits, check_command

TIMEOUT = "timeout"
ABSENT = "absent_tick"
STALE = "stale"
LATE = "late"

log = logging.getLogger(__name__)


# Two writers sending commands for one robot less than this many wall seconds
# apart are two controllers running at once (a restarted controller's first
# command comes well after its killed predecessor's last one).
DUPLICATE_WINDOW = 0.5


@dataclass
class _Slot:
    command: CheckedCommand | None = None
    received: float = -np.inf  # wall time of the newest accepted command, s
    present: bool = True
    writer: object = None  # the sender whose commands this robot follows
    writer_heard: float = -np.inf  # wall time of its newest message, s
    twist: CheckedCommand | None = None  # the newest cmd_vel (realtime only)
    twist_received: float = -np.inf  # its wall time, s


def _twist_command(robot: int, linear: float, angular: float) -> SimpleNamespace:
    """A cmd_vel Twist in the shape `check_command` reads (robot id, twist, LED off)."""
    twist = SimpleNamespace(linear=SimpleNamespace(x=linear), angular=SimpleNamespace(z=angular))
    return SimpleNamespace(robot_id=robot, led_state=0, twist=twist)


class CommandCollector:
    """Collects the robots' commands for one tick at a time.

    `robots` is N; `limits` bounds speeds; `timeout` and `resend` are wall
    seconds; `realtime` selects the real-time rules. Counters, per robot and
    reason, are in `counts` (a `Counter` keyed by ``(robot, reason)``).
    """

    def __init__(
        self,
        robots: int,
        limits: CommandLimits,
        *,
        timeout: float,
        resend: float,
        realtime: bool = False,
    ) -> None:
        if robots < 1:
            raise ValueError(f"robots must be at least 1, got {robots}")
        self.robots = robots
        self.limits = limits
        self.timeout = timeout
        self.resend = resend
        self.realtime = realtime
        self.tick = -1
        self.counts: Counter[tuple[int, str]] = Counter()
        self._slots = [_Slot() for _ in range(robots)]
        self._started = 0.0
        # Kept up to date by begin/offer, so that the arena's wait loop, which
        # asks after every message, costs O(1) per question, not O(N).
        self._waiting: set[int] = set()
        self._expected: set[int] = set()  # robots present when the tick began
        self._resend_at = np.inf
        self.duplicated: set[int] = set()
        """Robots that two controllers sent commands for at once (see `offer`)."""

    def count(self, robot: int, reason: str) -> None:
        """Count one problem; log its 1st, 10th, 100th, ... occurrence."""
        self.counts[(robot, reason)] += 1
        n = self.counts[(robot, reason)]
        if n == 10 ** (len(str(n)) - 1):
            log.warning("robot %d: %s (%d so far)", robot, reason, n)

    def begin(self, tick: int, now: float) -> None:
        """Start collecting tick `tick`; `now` is the wall time its observations went out, s."""
        self.tick = tick
        self._started = now
        self._resend_at = now + self.resend
        for slot in self._slots:
            if not self.realtime:
                slot.command = None
        if not self.realtime:
            self._expected = {i for i, s in enumerate(self._slots) if s.present}
            self._waiting = set(self._expected)

    def offer(self, robot: int, msg, now: float, writer: object = None) -> None:
        """Take robot `robot`'s command message (swarm_msgs/RobotCommand) received at `now`.

        `writer` identifies the controller that sent it (`msg.sender`). Messages
        from a second writer less than `DUPLICATE_WINDOW` s after the first
        one's put the robot in `duplicated` and are ignored; after that gap
        the new writer takes over (a restarted controller).
        """
        if not 0 <= robot < self.robots:
            return
        slot = self._slots[robot]
        if writer is not None:
            rival = slot.writer is not None and writer != slot.writer
            if rival and now - slot.writer_heard < DUPLICATE_WINDOW:
                self.duplicated.add(robot)
                return
            slot.writer, slot.writer_heard = writer, now
        if not slot.present:
            slot.present = True
            log.info("robot %d is back (command for tick %d)", robot, msg.tick)
        if msg.tick > self.tick:
            self.count(robot, DROP_WRONG_TICK)
            return
        if msg.tick < self.tick and not self.realtime:
            # An answer to an old tick: a duplicate after a resend, or a
            # rejoining robot's first reply. Harmless, counted apart.
            self.count(robot, LATE)
            return
        checked = check_command(msg, robot, self.limits)
        for problem in checked.problems:
            self.count(robot, problem)
        if checked.usable:
            slot.command = checked
            slot.received = now
            self._waiting.discard(robot)

    def offer_twist(self, robot: int, linear: float, angular: float, now: float) -> None:
        """Take a cmd_vel Twist for robot `robot` (m/s, rad/s) received at `now` (realtime only).

        Checked as a command is (NaN dropped, speeds clamped, counted); the
        robot counts as present.
        """
        if not self.realtime or not 0 <= robot < self.robots:
            return
        msg = _twist_command(robot, linear, angular)
        checked = check_command(msg, robot, self.limits)
        for problem in checked.problems:
            self.count(robot, problem)
        if checked.usable:
            slot = self._slots[robot]
            slot.twist, slot.twist_received, slot.present = checked, now, True

    def awaiting(self) -> bool:
        """True while a present robot has not answered the current tick (O(1))."""
        return bool(self._waiting)

    def waiting_for(self) -> list[int]:
        """Present robots that have not answered the current tick (lockstep)."""
        return sorted(self._waiting)

    def to_resend(self, now: float) -> list[int]:
        """Robots whose observation should go out again now (every resend period)."""
        if now < self._resend_at or not self._waiting:
            return []
        self._resend_at = now + self.resend
        return sorted(self._waiting)

    def ready(self, now: float) -> bool:
        """True when the world may step (lockstep: all present robots answered, or time is up)."""
        return not self._waiting or now - self._started >= self.timeout

    def next_deadline(self, now: float) -> float:
        """Wall seconds until the next resend or timeout is due (never negative)."""
        if not self._waiting:
            return 0.0
        return max(0.0, min(self._resend_at, self._started + self.timeout) - now)

    def take(self, now: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The tick's commands as arrays ``(N,)``: linear m/s, angular rad/s, led.

        Missing robots get zeros; they are counted, and in lockstep a robot
        that was waited for and timed out is marked absent.
        """
        linear = np.zeros(self.robots)
        angular = np.zeros(self.robots)
        led = np.zeros(self.robots, dtype=np.uint8)
        for i, slot in enumerate(self._slots):
            command = slot.command
            if self.realtime and command is not None and now - slot.received > self.timeout:
                self.count(i, STALE)
                command = slot.command = None
            if slot.twist is not None:
                if now - slot.twist_received <= self.timeout:
                    led[i] = command.led if command is not None else 0
                    linear[i], angular[i] = slot.twist.linear, slot.twist.angular
                    continue
                slot.twist = None  # a stopped teleop: the controller drives again
            if command is None:
                if self.realtime or i not in self._expected:
                    self.counts[(i, ABSENT)] += 1
                else:
                    self.count(i, TIMEOUT)
                    slot.present = False
                    log.warning("robot %d sent no command for tick %d: now absent", i, self.tick)
                continue
            linear[i], angular[i], led[i] = command.linear, command.angular, command.led
        return linear, angular, led

    def absent(self) -> list[int]:
        """Robots currently marked absent."""
        return [i for i, s in enumerate(self._slots) if not s.present]

    def totals(self) -> dict[str, int]:
        """Counts summed over robots, by reason."""
        out: Counter[str] = Counter()
        for (_, reason), n in self.counts.items():
            out[reason] += n
        return dict(sorted(out.items()))

    def per_robot(self) -> dict[str, dict[str, int]]:
        """Counts by robot (as a string key, for JSON) and reason."""
        out: dict[str, dict[str, int]] = {}
        for (robot, reason), n in sorted(self.counts.items()):
            out.setdefault(str(robot), {})[reason] = n
        return out
