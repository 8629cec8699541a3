"""The recorder node: every topic of the run into one rosbag2 bag (MCAP storage).

It does what ``ros2 bag record --all`` does, without rosbag2 (not installable
here): it watches the ROS graph, subscribes to each new topic with a raw
subscription (the CDR bytes as they travelled), and writes them with the
`rosbags` library, message definitions and type hashes included, so
``ros2 bag info``, Foxglove and `rosbags`/`mcap` readers all open the bag.
Timestamps are receive times on the wall clock, as rosbag2 records them; the
simulated time of each message is in its header or on ``/clock``.

On SIGINT or SIGTERM it stops subscribing, writes what it received and
closes the bag (the MCAP summary and ``metadata.yaml``), so the bag is
complete and readable. A SIGKILL leaves an MCAP file without its summary.

With ``--robots N`` it knows the run's topics in advance and subscribes to
``/world/events`` only after every other expected topic is subscribed and
matched; the arena, told to wait for recorders, starts ticking only once
``/world/events`` has a subscriber, so the bag starts at tick 0.
"""

from __future__ import annotations

import logging
import time
from collections import Counter
from pathlib import Path

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosbags.rosbag2 import StoragePlugin, Writer

from sim_world.ros import runtime, topics
from swarm_rl.experiments.provenance import code_version
from swarm_rl.ros.bagtypes import TypeStore, bag_qos, message_class

log = logging.getLogger("recorder")

EXCLUDED = ("/rosout", "/parameter_events")
"""Topics not recorded: ROS's own logging and parameter plumbing."""


def expected_topics(robots: int) -> set[str]:
    """The topics a run of `robots` robots publishes (see `sim_world.ros.topics`)."""
    names = {topics.CLOCK, topics.EVENTS, topics.MARKERS, topics.STATUS}
    for i in range(robots):
        names.update(topics.robot_topic(i, name) for name in topics.ROBOT_TOPICS)
    return names


class Recorder(Node):
    """Subscribes to every topic in the graph (raw) and writes each message to `writer`.

    `robots` (0 = unknown) makes it hold back ``/world/events`` until the
    other expected topics are matched, see the module docstring.
    """

    def __init__(self, writer: Writer, robots: int = 0) -> None:
        super().__init__("recorder")
        self.writer = writer
        self.types = TypeStore()
        self.connections: dict[str, object] = {}
        self.counts: Counter[str] = Counter()
        self.expected = expected_topics(robots) if robots else set()
        self.closed = False
        self.create_timer(0.1, self.discover)

    def discover(self) -> None:
        """Subscribe to topics that appeared in the graph since the last look."""
        for name, types in self.get_topic_names_and_types():
            if name in self.connections or name in EXCLUDED or len(types) != 1:
                continue
            if not self.get_publishers_info_by_topic(name):
                # Seen through a subscriber only (a controller's /clock or its
                # observations before the arena runs): nothing to record yet, and
                # no offered QoS to adapt to and write into metadata.yaml.
                continue
            if name == topics.EVENTS and not self._others_matched():
                continue
            self._subscribe(name, types[0])

    def _others_matched(self) -> bool:
        others = self.expected - {topics.EVENTS}
        if not others <= self.connections.keys():
            return False
        return all(self.count_publishers(name) > 0 for name in others)

    def _subscribe(self, name: str, msgtype: str) -> None:
        self.types.ensure(msgtype)
        offered = [info.qos_profile for info in self.get_publishers_info_by_topic(name)]
        # Match what is offered, as rosbag2 does: a best-effort writer needs
        # a best-effort reader, and latched writers a transient-local one.
        qos = QoSProfile(
            history=topics.RECORDER.history,
            depth=topics.RECORDER.depth,
            reliability=topics.RECORDER.reliability,
            durability=topics.RECORDER.durability,
        )
        if offered and all(p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in offered):
            qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
        if any(p.reliability == ReliabilityPolicy.BEST_EFFORT for p in offered):
            qos.reliability = ReliabilityPolicy.BEST_EFFORT
        self.connections[name] = self.writer.add_connection(
            name,
            msgtype,
            typestore=self.types.store,
            offered_qos_profiles=[bag_qos(p) for p in offered],
        )
        self.create_subscription(
            message_class(msgtype),
            name,
            lambda data, topic=name: self._write(topic, data),
            qos,
            raw=True,
        )
        log.info("recording %s [%s]", name, msgtype)

    def _write(self, topic: str, data: bytes) -> None:
        if self.closed:
            return
        self.writer.write(self.connections[topic], time.time_ns(), data)
        self.counts[topic] += 1


def main(args: list[str] | None = None) -> None:
    """Entry point of ``ros2 run swarm_rl recorder --out BAG_DIR [--robots N]``."""
    own, _ = runtime.start(args, "recorder")
    parser = runtime.parser("recorder", "Record every topic of the run into a rosbag2 bag (MCAP).")
    parser.add_argument("--out", required=True, type=Path, help="bag directory (must not exist)")
    parser.add_argument("--robots", type=int, default=0, help="robots in the run (0: unknown)")
    options = parser.parse_args(own)
    if options.out.exists():
        parser.error(f"--out {options.out}: already exists; rosbag2 bags are never overwritten")
    if options.robots < 0:
        parser.error(f"--robots {options.robots}: must be 0 (unknown) or more")
    stop = runtime.StopFlag().install()
    writer = Writer(options.out, version=9, storage_plugin=StoragePlugin.MCAP)
    try:
        writer.open()
    except OSError as error:
        parser.exit(2, f"recorder: --out {options.out}: cannot create the bag: {error.strerror}\n")
    # provenance (issue 12): the code that made the run, in metadata.yaml's custom_data
    writer.set_custom_data("swarm_rl.code_version", code_version())
    node = Recorder(writer, options.robots)
    executor = runtime.make_executor()
    executor.add_node(node)
    try:
        runtime.spin(executor, stop)
    finally:
        node.closed = True
        writer.close()
        total = sum(node.counts.values())
        log.info(
            "bag %s closed (%s): %d messages on %d topics",
            options.out,
            stop.reason,
            total,
            len(node.counts),
        )
        node.destroy_node()
        runtime.finish(executor)


if __name__ == "__main__":
    main()
