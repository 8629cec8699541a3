"""The controllers' and the recorder's side of the start-up handshake.

Each announces itself (swarm_msgs/Announce: role, robot id, sender,
protocol version, node name, the topics it publishes, its settings) on a
reliable transient-local topic, first with run 0 and again with the
arena's run id each time it hears a new one on ``/swarm/run``; the arena
starts when every announcement it waits for names its run
(`sim_world.ros.handshake`). A new run id after another one means the
arena was restarted: a controller then forgets its per-run state before it
announces (`ControllerNode.new_run`), so it answers the new arena's tick 0.

The arena's announcement carries its robot ids and its world settings: a
controller takes the world's tick (``world.dt``), the arena's geometry
(``world.arena``: side, bases) and the robots that exist there from it
(`arena_terms`), never from a world.yaml of its own, so each quantity has one
key, the arena's.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from swarm_msgs.msg import Announce

from swarm_contracts.ros import topics
from swarm_contracts.ros.protocol import PROTOCOL
from swarm_rl.robot import ArenaGeometry, RobotBatch

log = logging.getLogger("handshake")


class Announcer:
    """Announcements of node `node` on `topic` (role `role`), answering the arena's run ids.

    `on_run(previous, msg)` is called when a new run id arrives (`previous`
    is the old one, 0 for the first), before the announcement goes out; when
    it returns False (the node refuses the run) nothing is announced.
    With `automatic` False nothing is announced until `announce` is called
    (the recorder announces once it records everything).
    """

    def __init__(
        self, node: Any, role: int, robots: list[int], sender: int, *,
        publishes: list[str], settings: str = "",
        on_run: Callable[[int, Announce], bool | None] | None = None, automatic: bool = True,
    ) -> None:  # fmt: skip
        topic, qos = (
            (topics.RECORDER_ANNOUNCE, topics.RECORDER_WRITER)
            if role == Announce.ROLE_RECORDER
            else (topics.ANNOUNCE, topics.ANNOUNCE_WRITER)
        )
        self.pub = node.create_publisher(Announce, topic, qos)
        self.message = Announce(
            role=role, protocol=PROTOCOL, robot_ids=robots, sender=sender, run=0,
            node=node.get_fully_qualified_name(), publishes=publishes, settings=settings,
        )  # fmt: skip
        self.arena: Announce | None = None
        """The arena's newest announcement (its run id, robots, topics, settings)."""
        self.on_run, self.automatic = on_run, automatic
        node.create_subscription(Announce, topics.RUN, self._on_run, topics.ANNOUNCE_READER)
        if automatic:
            self.announce()

    @property
    def run(self) -> int:
        """The run id this node last heard from an arena (0: none yet)."""
        return 0 if self.arena is None else self.arena.run

    def announce(self) -> None:
        """Publish this node's announcement for the current run."""
        self.message.run = self.run
        self.pub.publish(self.message)

    def leave(self, timeout: float = 1.0) -> None:
        """Withdraw this node (a clean stop); wait up to `timeout` s for the arena to have it."""
        self.message.leaving = True
        self.announce()
        from rclpy.duration import Duration

        self.pub.wait_for_all_acked(Duration(seconds=timeout))

    def _on_run(self, msg: Announce) -> None:
        if msg.role != Announce.ROLE_ARENA or msg.run == 0 or msg.run == self.run:
            return
        if msg.protocol != PROTOCOL:
            log.error("%s: the arena %s speaks handshake protocol %d, this node %d",
                      self.message.node, msg.node, msg.protocol, PROTOCOL)  # fmt: skip
        previous, self.arena = self.run, msg
        if self.on_run is not None and self.on_run(previous, msg) is False:
            return
        if self.automatic:
            self.announce()


@dataclass(frozen=True)
class ArenaTerms:
    """What a robot takes from the arena's announcement: the world's tick, the arena, its
    robots."""

    dt: float
    """The world's tick (``world.dt``), s: an observation of tick k is at k * dt."""
    geometry: ArenaGeometry
    """The arena's side and bases (``world.arena``)."""
    robots: tuple[int, ...] = ()
    """The ids of the robots the arena runs (the announcement's ``robot_ids``)."""

    def robot_error(self, robot: int) -> str:
        """Why robot `robot` cannot run here ('' if it can): the arena has no such robot."""
        if robot in self.robots:
            return ""
        ids = self.robots
        have = "no robots" if not ids else f"robots {_span(ids)}"
        return f"it runs {have}, not robot {robot}"


def arena_terms(msg: Announce) -> ArenaTerms:
    """The dt and arena geometry in the arena's announcement `msg` (its settings, JSON).

    ValueError, naming the arena, when its settings do not hold them.
    """
    try:
        world = json.loads(msg.settings)
        arena, bases = world["arena"], world["arena"]["bases"]
        centres = np.array([base["centre"] for base in bases], dtype=float).reshape(-1, 2)
        radii = np.array([base["radius"] for base in bases], dtype=float)
        geometry = ArenaGeometry(float(arena["side"]), centres, radii)
        robots = tuple(int(robot) for robot in msg.robot_ids)
        return ArenaTerms(float(world["dt"]), geometry, robots)
    except (ValueError, KeyError, TypeError) as error:
        raise ValueError(
            f"the arena {msg.node} announced no usable world settings (dt, arena side and "
            f"bases): {type(error).__name__}: {error}"
        ) from None


def _span(ids: tuple[int, ...]) -> str:
    """``0-35`` for consecutive ids, else ``0, 2, 5``."""
    if list(ids) == list(range(ids[0], ids[0] + len(ids))):
        return f"{ids[0]}-{ids[-1]}" if len(ids) > 1 else str(ids[0])
    return ", ".join(map(str, ids))


def carried_over(brain: RobotBatch) -> RobotBatch:
    """A fresh `brain` for a new run that keeps only what it learned.

    Kept: the learner tables (`RobotBatch.learner_arrays`: what the robot
    learned, as ``--policy-in`` with a policy-only file would give it).
    New: everything that belonged to the old world (stage, foraging and
    avoidance state, counters) and the random streams, which start again
    from the seed, as in any run's tick 0.
    """
    fresh = RobotBatch(brain.config, brain.geometry, brain.streams.seeds.tolist(),
                       brain.robot_ids.tolist(), dt=brain.dt, learning=brain.learning,
                       core=brain.core_request)  # fmt: skip
    learned = brain.learner_arrays()
    for name, target in fresh.learner_arrays().items():
        np.copyto(target, learned[name])
    return fresh
