"""An outside controller's handshake, from docs/ros.md alone (rclpy and swarm_msgs only)."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from swarm_msgs.msg import Announce

LATCHED = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)  # fmt: skip


class Announcement:
    """Announces `node` as the controller of `robot` with `sender`, for every run it hears."""

    def __init__(self, node, robot: int, sender: int, publishes: list[str], protocol=None) -> None:
        self.pub = node.create_publisher(Announce, "/swarm/announce", LATCHED)
        self.msg = Announce(
            role=Announce.ROLE_CONTROLLER, robot_ids=[robot], sender=sender,
            protocol=Announce.PROTOCOL_VERSION if protocol is None else protocol,
            node=node.get_fully_qualified_name(), publishes=publishes,
        )  # fmt: skip
        node.create_subscription(Announce, "/swarm/run", self._on_run, LATCHED)

    def _on_run(self, run: Announce) -> None:
        self.msg.run = run.run
        self.pub.publish(self.msg)
