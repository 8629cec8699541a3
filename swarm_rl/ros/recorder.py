"""The recorder node: every topic of the run into one rosbag2 bag (MCAP storage).

It does what ``ros2 bag record --all`` does, without rosbag2 (not installable
here): it watches the ROS graph, subscribes to each new topic with a raw
subscription (the CDR bytes as they travelled), and writes them with the
`rosbags` library, message definitions and type hashes included, so
``ros2 bag info``, Foxglove and `rosbags`/`mcap` readers all open the bag.
Log times (`--log-time`) are simulated by default: each message is logged
at the time of the newest ``/clock`` the recorder has received, the
simulated time of the tick (a message of tick k that overtakes tick k's
``/clock`` is logged one tick early; those before the first ``/clock`` at 0),
so a replay or the Foxglove timeline shows simulated seconds. ``--log-time
receive`` keeps the wall-clock receive times rosbag2 records.
``metadata.yaml``'s ``custom_data`` says which (``swarm_rl.log_time``) and
how many wall seconds lay between the first and last message received
(``swarm_rl.wall_seconds``).

On SIGINT or SIGTERM it stops subscribing, writes what it received and
closes the bag (the MCAP summary and ``metadata.yaml``), so the bag is
complete and readable. A SIGKILL leaves an MCAP file without its summary.

It takes part in the start-up handshake (`swarm_rl.ros.announcer`): it
hears the arena's run id and topics on ``/swarm/run`` and the controllers'
announcements (with the topics each publishes) on ``/swarm/announce``, and
subscribes to ``/world/events`` only once every robot of the arena has a
controller announced and every announced topic is subscribed and matched.
Then it announces itself on ``/swarm/recorder``; the arena, told to wait for
recorders, starts ticking only then, so the bag starts at tick 0 with every
topic. With ``--robots N`` it holds ``/world/events`` back until an arena
has announced itself; without, it records whatever it finds. On a clean
stop it withdraws its announcement (``leaving``), so the arena tells a
recorder stopped on purpose from one that died (docs/ros.md, "Faults").

``metadata.yaml``'s ``custom_data`` gets ``swarm_rl.code_version`` and
``swarm_rl.settings_hash``: the hash of the arena's world settings and the
controllers' robot settings as announced (`provenance.settings_hash`, the
``config_hash`` of results rows; several, comma-separated, when the
controllers' robot settings differ).
"""

from __future__ import annotations

import json
import logging
import secrets
import struct
import time
from collections import Counter
from pathlib import Path

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosbags.rosbag2 import StoragePlugin, Writer
from swarm_msgs.msg import Announce

from swarm_contracts.provenance import code_version, settings_hash_of
from swarm_contracts.ros import runtime, topics
from swarm_rl.ros.announcer import Announcer
from swarm_rl.ros.bagtypes import TypeStore, bag_qos, message_class

log = logging.getLogger("recorder")

EXCLUDED = ("/rosout", "/parameter_events")
"""Topics not recorded: ROS's own logging and parameter plumbing."""


class Recorder(Node):
    """Subscribes to every topic in the graph (raw) and writes each message to `writer`.

    `robots` (0 = unknown) makes it hold back ``/world/events`` until an
    arena announced itself and the run's other topics are matched, see the
    module docstring.
    """

    def __init__(self, writer: Writer, robots: int = 0, log_time: str = "sim") -> None:
        super().__init__("recorder")
        self.writer = writer
        self.sim_time = log_time == "sim"
        self.clock_ns = 0  # the newest /clock received, simulated ns
        self.first_ns = self.last_ns = 0  # wall ns of the first and the last message
        self.types = TypeStore()
        self.connections: dict[str, object] = {}
        self.counts: Counter[str] = Counter()
        self.subscriptions_by_topic: dict[str, object] = {}
        self.robots = robots
        self.closed = False
        self.failed = ""
        """Why the bag could not be written ('' while it can): then the recorder stops."""
        self.controllers: dict[int, Announce] = {}  # sender -> newest announcement
        self.announced = 0  # the run id this recorder announced itself for
        self.create_subscription(Announce, topics.ANNOUNCE, self._on_controller,
                                 topics.ANNOUNCE_READER)  # fmt: skip
        self.announcer = Announcer(self, Announce.ROLE_RECORDER, [], secrets.randbits(63) | 1,
                                   publishes=[], automatic=False)  # fmt: skip
        self.create_timer(0.1, self.discover)

    def _on_controller(self, msg: Announce) -> None:
        if msg.role == Announce.ROLE_CONTROLLER and msg.sender:
            self.controllers[msg.sender] = msg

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
        run = self.announcer.run
        if run and self.announced != run and self._recording_events():
            self.announced = run
            self.announcer.announce()
            log.info("recording every topic of run %016x: announced", run)

    def run_topics(self) -> set[str] | None:
        """The topics the arena and its run's controllers announced (None: not all known yet)."""
        arena = self.announcer.arena
        if arena is None:
            return None
        ours = [m for m in self.controllers.values() if m.run == arena.run and not m.leaving]
        if not {int(r) for r in arena.robot_ids} <= {int(r) for m in ours for r in m.robot_ids}:
            return None
        return {*arena.publishes, *(name for m in ours for name in m.publishes)}

    def _others_matched(self) -> bool:
        expected = self.run_topics()
        if expected is None:
            return not self.robots  # told the run's size: wait for its arena
        others = expected - {topics.EVENTS}
        if not others <= self.connections.keys():
            return False
        return all(self.count_publishers(name) > 0 for name in others)

    def _recording_events(self) -> bool:
        sub = self.subscriptions_by_topic.get(topics.EVENTS)
        return sub is not None and sub.get_publisher_count() > 0

    def settings_hashes(self) -> str:
        """`provenance.settings_hash` of the announced world and robot settings ('' unknown)."""
        arena = self.announcer.arena
        if arena is None or not arena.settings:
            return ""
        world = json.loads(arena.settings)
        robots = {m.settings for m in self.controllers.values() if m.settings}
        hashes = sorted({settings_hash_of(world, json.loads(robot)) for robot in robots})
        return ",".join(hashes)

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
        self.subscriptions_by_topic[name] = self.create_subscription(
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
        now = self.last_ns = time.time_ns()
        self.first_ns = self.first_ns or now
        if topic == topics.CLOCK:
            self.clock_ns = clock_nanoseconds(data)
        stamp = self.clock_ns if self.sim_time else now
        try:
            self.writer.write(self.connections[topic], stamp, data)
        except OSError as error:  # a full disk, a lost mount: what is written stays readable
            self.failed, self.closed = error.strerror or str(error), True
            return
        self.counts[topic] += 1

    def wall_seconds(self) -> float:
        """Wall seconds between the first and the last message received."""
        return (self.last_ns - self.first_ns) * 1e-9


def clock_nanoseconds(data: bytes) -> int:
    """The time of a rosgraph_msgs/Clock from its CDR bytes, ns.

    After the 4-byte encapsulation header (its second byte 1: little endian)
    come ``int32 sec`` and ``uint32 nanosec``.
    """
    sec, nanosec = struct.unpack_from("<iI" if data[1] & 1 else ">iI", data, 4)
    return sec * 1_000_000_000 + nanosec


def main(args: list[str] | None = None) -> None:
    """Entry point of ``ros2 run swarm_rl recorder --out BAG_DIR [--robots N]``."""
    own, _ = runtime.start(args, "recorder")
    parser = runtime.parser("recorder", "Record every topic of the run into a rosbag2 bag (MCAP).")
    parser.add_argument("--out", required=True, type=Path, help="bag directory (must not exist)")
    parser.add_argument("--robots", type=int, default=0, help="robots in the run (0: unknown)")
    parser.add_argument("--log-time", choices=("sim", "receive"), default="sim",
                        help="simulated (the newest /clock; default) or receive time")  # fmt: skip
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
    writer.set_custom_data("swarm_rl.log_time", options.log_time)
    node = Recorder(writer, options.robots, options.log_time)
    executor = runtime.make_executor()
    executor.add_node(node)
    try:
        runtime.spin(executor, stop, lambda: node.failed and stop.set("write failed"))
    finally:
        node.closed = True
        if not node.failed:  # stopped on purpose: the arena need not stop the run
            node.announcer.leave()
        _close(writer, node, options.out)
        total = sum(node.counts.values())
        log.info(
            "bag %s closed (%s): %d messages on %d topics",
            options.out,
            stop.reason,
            total,
            len(node.counts),
        )
        node.destroy_node()
        runtime.finish(executor, 1 if node.failed else 0)
    if node.failed:
        raise SystemExit(1)


def _close(writer: Writer, node: Recorder, out: Path) -> None:
    """Close the bag; a failed write (or close) is one line naming the cause and the cure.

    A recorder that cannot write does not withdraw its announcement: the arena
    then takes it for lost and stops the run (one line and the recover command),
    instead of running on unrecorded.
    """
    try:
        if hashes := node.settings_hashes():
            writer.set_custom_data("swarm_rl.settings_hash", hashes)
        writer.set_custom_data("swarm_rl.wall_seconds", f"{node.wall_seconds():.3f}")
        writer.close()
    except OSError as error:
        node.failed = node.failed or error.strerror or str(error)
    if node.failed:
        log.error("cannot write the bag %s: %s; the run is stopped, and `python -m "
                  "swarm_harness.bag recover %s` reads what was written", out, node.failed,
                  out)  # fmt: skip


if __name__ == "__main__":
    main()
