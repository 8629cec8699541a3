"""Who announced themselves to the arena: the handshake's bookkeeping (no rclpy, no DDS).

The arena feeds it every swarm_msgs/Announce it hears on ``/swarm/announce``
(controllers) and ``/swarm/recorder`` (recorders) and asks it who is
missing, who is there twice, and what it must refuse. Only announcements of
the arena's own run id count (a controller announces with run 0 before it
has heard an arena, and again with the arena's run id once it has, having
reset what belongs to the previous run); a wrong protocol version, a wrong
role for the topic, a zero sender or robot ids outside the world are
refused whatever run they name. Which identities the run has is thus what
the nodes say, never what the ROS graph shows (a dead process's readers and
writers can stay listed for minutes; a foreign node can subscribe to any
topic).
"""

from __future__ import annotations

from dataclasses import dataclass

from swarm_msgs.msg import Announce

from swarm_contracts.ros.protocol import PROTOCOL

REFUSED = "refused_sender"
"""The fault count of commands from a sender whose announcement was refused."""
REFUSED_KEPT = 1024
"""Refused senders remembered (beyond them a forger's commands count as unannounced)."""
UNANNOUNCED = "unannounced_sender"
"""The fault count of commands from a sender never announced for that robot in this run."""

ROLES = {
    Announce.ROLE_ARENA: "arena",
    Announce.ROLE_CONTROLLER: "controller",
    Announce.ROLE_RECORDER: "recorder",
}


@dataclass(frozen=True)
class Member:
    """One announced node."""

    role: int
    sender: int
    node: str
    robots: tuple[int, ...]
    settings: str


def ranges(ids: list[int]) -> str:
    """``[0, 1, 2]`` as ``0, 1, 2`` (for messages)."""
    return ", ".join(str(i) for i in ids)


class Roster:
    """The announced controllers and recorders of run `run` of a world of `robots` robots."""

    def __init__(self, robots: int, run: int) -> None:
        self.robots, self.run = robots, run
        self.controllers: dict[int, dict[int, Member]] = {}
        """robot -> sender -> the controller announced for it in this run."""
        self.recorders: dict[int, Member] = {}
        """sender -> a recorder announced for this run (and not gone)."""
        self.left: dict[int, Member] = {}
        """sender -> a recorder that withdrew itself (stopped cleanly)."""
        self.refused: dict[int, str] = {}
        """sender -> why its announcement was refused (the arena drops its commands)."""

    def offer(self, msg: Announce, role: int) -> tuple[str, Member | None]:
        """Take an announcement heard on `role`'s topic.

        Returns ``(problem, member)``: a one-line reason when it is refused
        ('' otherwise), and the member it added (None when it was refused,
        of another run, or a withdrawal).
        """
        problem = self._problem(msg, role)
        if problem:
            if len(self.refused) < REFUSED_KEPT:  # forged senders must not grow it forever
                self.refused.setdefault(msg.sender, problem)
            return problem, None
        if msg.run != self.run:
            return "", None
        member = Member(msg.role, msg.sender, msg.node, tuple(int(r) for r in msg.robot_ids),
                        msg.settings)  # fmt: skip
        if role == Announce.ROLE_RECORDER:
            if msg.leaving:
                self.recorders.pop(msg.sender, None)
                self.left[msg.sender] = member
                return "", None
            self.recorders[msg.sender] = member
            return "", member
        if msg.leaving:
            return "", None
        for robot in member.robots:
            self.controllers.setdefault(robot, {})[msg.sender] = member
        return "", member

    def _problem(self, msg: Announce, role: int) -> str:
        who = f"{msg.node or 'a node without a name'} (sender {msg.sender})"
        if msg.protocol != PROTOCOL:
            return (f"{who} speaks handshake protocol {msg.protocol}, this arena "
                    f"{PROTOCOL}: run nodes of one version")  # fmt: skip
        if msg.role != role:
            given = ROLES.get(msg.role, f"role {msg.role}")
            return f"{who} announced itself as {given} on the {ROLES[role]}s' topic"
        if msg.sender == 0:
            return f"{who} announced sender 0; a sender must be a non-zero random number"
        if role == Announce.ROLE_CONTROLLER:
            outside = [int(r) for r in msg.robot_ids if r >= self.robots]
            if not len(msg.robot_ids) or outside:
                return (f"{who} announced robots {ranges(outside) or 'none'}; this world "
                        f"has robots 0-{self.robots - 1}")  # fmt: skip
        return ""

    def standing(self, robot: int, sender: int) -> str:
        """Why commands for `robot` from `sender` are dropped ('' when they are not).

        Only a controller announced for that robot in this run may drive it: a
        refused sender's commands are `REFUSED`, those of a sender that never
        announced itself for the robot `UNANNOUNCED` (a stray or foreign node:
        counted and dropped, never taken for a second controller).
        """
        if sender in self.refused:
            return REFUSED
        return "" if sender in self.controllers.get(robot, ()) else UNANNOUNCED

    def missing(self) -> list[int]:
        """Robots no controller announced itself for in this run."""
        return [i for i in range(self.robots) if not self.controllers.get(i)]

    def duplicated(self) -> dict[int, list[Member]]:
        """Robots two (or more) controllers announced themselves for in this run."""
        return {r: list(m.values()) for r, m in sorted(self.controllers.items()) if len(m) > 1}

    def duplicate_error(self) -> str:
        """The one-line error for `duplicated` ('' when there is none)."""
        twice = self.duplicated()
        if not twice:
            return ""
        names = "; ".join(
            f"robot {r}: " + ", ".join(f"{m.node} (sender {m.sender})" for m in members)
            for r, members in twice.items()
        )
        return (f"more than one controller announced itself for robots {ranges(list(twice))} "
                f"({names}); each robot id must run exactly once")  # fmt: skip

    def controller_settings(self) -> set[str]:
        """The distinct robot settings (JSON) the announced controllers gave."""
        return {m.settings for by in self.controllers.values() for m in by.values() if m.settings}
