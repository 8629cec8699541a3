"""The arena's side of the start-up handshake: its run id out, announcements in.

The arena draws a random run id and publishes it on ``/swarm/run``
(transient local: every controller and recorder gets it whenever it
starts). Each controller announces itself on ``/swarm/announce`` and each
recorder on ``/swarm/recorder`` with that run id (swarm_msgs/Announce);
`sim_world.ros.roster` keeps who did. Tick 0 comes only when

- every robot has exactly one controller announced for this run, and that
  robot's observation reader and command writer (typed: a publisher of
  another type on ``/robot_<i>/command`` does not count) are matched;
- with ``arena.recorders: R``, R recorders announced for this run (a
  recorder announces only once it records every topic of the run) and
  ``/world/events`` is matched to R readers.

It refuses at once (`StartupError`, exit 2) a protocol-version mismatch, a
wrong role, sender 0 and two controllers for one robot; after
``arena.startup_timeout`` wall seconds without progress (no controller or
recorder newly announced and matched) it names what is missing. The clock
restarts at each step forward, so a swarm that is slow to start on a slow
or loaded machine (36 processes importing numba on 2 cores) is waited for,
and a dead or absent one is named within the timeout of the last arrival.
During the run it watches the recorders' liveliness (`topics.RECORDER_LEASE`): one that
disappears without withdrawing itself (its ``leaving`` announcement, sent
when it closes its bag) has died, and the arena stops the run.
"""

from __future__ import annotations

import json
import logging
import secrets
import time
from typing import Any

from rclpy.event_handler import SubscriptionEventCallbacks
from swarm_msgs.msg import Announce

from sim_world.ros.roster import Roster, ranges
from swarm_contracts.ros import runtime, topics
from swarm_contracts.ros.protocol import PROTOCOL

log = logging.getLogger("arena")
RECHECK = 1.0  # wall s after a liveliness change before the recorders are counted


class StartupError(RuntimeError):
    """The run cannot start: a node refused, or missing after the start-up timeout."""


class ArenaHandshake:
    """The handshake of arena node `node` (an `ArenaNode`: obs_pubs, command_subs, events_pub)."""

    def __init__(self, node: Any, recorders: int) -> None:
        self.node, self.required = node, recorders
        self.run = secrets.randbits(63) | 1
        self.roster = Roster(node.robots, self.run)
        self.started = False
        self.alive = 0  # recorders' writers alive, from the liveliness events
        self.recheck_at: float | None = None
        self.problems: list[str] = []  # refusals heard before tick 0
        self.refusals = 0  # refused announcements of new senders heard after tick 0
        node.create_subscription(Announce, topics.ANNOUNCE, self._on_controller,
                                 topics.ANNOUNCE_READER)  # fmt: skip
        node.create_subscription(
            Announce, topics.RECORDER_ANNOUNCE, self._on_recorder, topics.RECORDER_READER,
            event_callbacks=SubscriptionEventCallbacks(liveliness=self._on_liveliness),
        )  # fmt: skip
        self.run_pub = node.create_publisher(Announce, topics.RUN, topics.ANNOUNCE_WRITER)
        published = [topics.CLOCK, topics.EVENTS, topics.MARKERS, topics.STATUS]
        published += [topics.robot_topic(i, topics.OBSERVATION) for i in range(node.robots)]
        published += node.standard.names() if node.standard is not None else []
        self.published = published  # what the arena announces it publishes
        self.run_pub.publish(Announce(
            role=Announce.ROLE_ARENA, protocol=PROTOCOL, robot_ids=list(range(node.robots)),
            sender=self.run, run=self.run, node=node.get_fully_qualified_name(),
            publishes=published, settings=json.dumps(node.config.model_dump(mode="json")),
        ))  # fmt: skip
        if node.settings.wait_for_controllers or recorders:
            log.info("run %016x: waiting for the announcements of %s%s", self.run,
                     f"{node.robots} controllers" if node.settings.wait_for_controllers else "",
                     f" and {recorders} recorder(s)" if recorders else "")  # fmt: skip

    # ---- what is heard ---------------------------------------------------------
    def _on_controller(self, msg: Announce) -> None:
        self._take(msg, Announce.ROLE_CONTROLLER)

    def _on_recorder(self, msg: Announce) -> None:
        self._take(msg, Announce.ROLE_RECORDER)

    def _take(self, msg: Announce, role: int) -> None:
        known = msg.sender in self.roster.refused
        problem, member = self.roster.offer(msg, role)
        if problem:
            if not self.started:
                self.problems.append(problem)
            elif not known:
                self.refusals += 1
                if self.refusals == 10 ** (len(str(self.refusals)) - 1):  # 1st, 10th, 100th...
                    log.error("%s: refused, its commands are dropped (%d refused so far)",
                              problem, self.refusals)  # fmt: skip
            return
        if msg.leaving and msg.run == self.run and role == Announce.ROLE_RECORDER:
            log.warning("recorder %s withdrew itself (its bag is closed): the run goes on "
                        "unrecorded", msg.node)  # fmt: skip
        elif member is not None and self.started:
            log.info("%s %s announced itself (robots %s, sender %d)", "controller"
                     if member.robots else "recorder", member.node, ranges(list(member.robots)),
                     member.sender)  # fmt: skip

    def _on_liveliness(self, info: Any) -> None:
        self.alive = info.alive_count
        self.recheck_at = time.monotonic() + RECHECK

    def standing(self, robot: int, sender: int) -> str:
        """Why `sender`'s commands for `robot` are dropped, '' if not (`Roster.standing`)."""
        return self.roster.standing(robot, sender)

    # ---- start-up --------------------------------------------------------------
    def unmatched(self, readers: int | None = None) -> list[int]:
        """Announced robots whose observation readers or (typed) command writer are not matched.

        `readers`: the observation readers each robot needs (default: its
        controller and every recorder the arena waits for).
        """
        node, want = self.node, 1 + self.required if readers is None else readers
        return [
            i
            for i in range(node.robots)
            if self.roster.controllers.get(i)
            and (
                node.obs_pubs[i].get_subscription_count() < want
                or node.command_subs[i].get_publisher_count() < 1
            )
        ]

    def recorders_ready(self) -> bool:
        """True when the recorders the arena waits for announced and are matched."""
        if len(self.roster.recorders) < self.required:
            return False
        return self.node.events_pub.get_subscription_count() >= self.required

    def wait(self, executor: Any, stop: runtime.StopFlag, timeout: float) -> None:
        """Spin until the run may start; StartupError on a refusal or `timeout` s without progress.

        Progress is one more controller announced and matched, or the
        recorders becoming ready; each restarts the `timeout`.
        """
        deadline = time.monotonic() + timeout
        reported = None
        fewest, had_recorders = None, False  # the best seen so far
        while not stop:
            if self.problems:
                raise StartupError(self.problems[0])
            if error := self.roster.duplicate_error():
                raise StartupError(error)
            missing, unmatched = self.roster.missing(), self.unmatched()
            if not self.node.settings.wait_for_controllers:
                missing, unmatched = [], []
            recorders = self.recorders_ready()
            if not missing and not unmatched and recorders:
                self.started = True
                return
            state = (len(missing) + len(unmatched), recorders)
            if fewest is None or state[0] < fewest or (recorders and not had_recorders):
                deadline = time.monotonic() + timeout  # progress
                fewest = state[0] if fewest is None else min(fewest, state[0])
                had_recorders |= recorders
            if state != reported:
                reported = state
                log.info("waiting for %d of %d controllers%s", len(missing) + len(unmatched),
                         self.node.robots, "" if recorders else " and the recorder")  # fmt: skip
            if time.monotonic() > deadline:
                raise StartupError(self._timeout_error(missing, unmatched, timeout))
            executor.spin_once(timeout_sec=0.05)

    def _timeout_error(self, missing: list[int], unmatched: list[int], timeout: float) -> str:
        after = f"after {timeout:g} s without progress (arena.startup_timeout)"
        heard = len(self.roster.recorders)
        if unmatched and heard < self.required:
            # a robot whose only unmatched reader is the recorder's lacks the recorder
            unmatched = [i for i in unmatched if i in self.unmatched(readers=1)]
        if missing or unmatched:
            why = []
            if missing:
                why.append(f"robots {ranges(missing)}: none announced itself on {topics.ANNOUNCE}")
            if unmatched:
                why.append(f"robots {ranges(unmatched)}: announced, but the observation reader "
                           "or the swarm_msgs/RobotCommand writer is not matched")  # fmt: skip
            return f"no controller matched for robots {ranges(missing + unmatched)} {after}: " + (
                "; ".join(why)
            )
        if heard < self.required:
            return (f"no recorder announced itself on {topics.RECORDER_ANNOUNCE} {after} "
                    f"(arena.recorders: {self.required}, heard {heard})")  # fmt: skip
        return f"the recorder announced itself, but {topics.EVENTS} is not matched to it {after}"

    # ---- during the run --------------------------------------------------------
    def recorder_lost(self, now: float) -> str:
        """A one-line reason when a recorder the run needs has died ('' otherwise)."""
        if not self.started or not self.required or self.recheck_at is None:
            return ""
        if now < self.recheck_at:
            return ""
        self.recheck_at = None
        if self.alive + len(self.roster.left) >= self.required:
            return ""
        names = ", ".join(m.node for m in self.roster.recorders.values()) or "the recorder"
        return (f"{names} died (no sign of life for {topics.RECORDER_LEASE:g} s, and it did not "
                "withdraw itself): the run is stopped, its bag lacks what follows; "
                "`python -m swarm_harness.bag recover BAG` reads what it wrote")  # fmt: skip
