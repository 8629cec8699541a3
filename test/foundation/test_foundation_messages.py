"""The generated interface package: it imports, and its messages cross DDS intact."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parents[1]


def test_generated_messages_import_with_their_constants() -> None:
    from swarm_msgs.msg import DecisionRecord, RobotObservation, WorldEvent

    assert RobotObservation.KIND_WALL == 2
    assert WorldEvent.PUCK_DELIVERED == 2
    assert DecisionRecord.ACTIONS_ALGORITHMIC == 1
    observation = RobotObservation()
    assert len(observation.kind) == 8
    assert len(observation.neighbour_heading) == 8


def test_every_message_field_is_documented() -> None:
    # Each field of each custom message sits in a block (lines between blank
    # lines) that a comment opens: its unit and meaning.
    for path in sorted((HERE.parent / "msg_defs" / "msg").glob("*.msg")):
        commented = False
        for number, line in enumerate(path.read_text().splitlines(), start=1):
            stripped = line.strip()
            if not stripped:
                commented = False
            elif stripped.startswith("#"):
                commented = True
            else:
                assert commented, f"{path.name}:{number}: {stripped!r} has no comment"


@pytest.mark.ros
def test_each_custom_message_crosses_dds_between_processes(source_env) -> None:
    import rclpy
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import serialize_message
    from sample_messages import ALL

    child = subprocess.Popen(
        [sys.executable, str(HERE / "support" / "publish_samples.py")],
        env=source_env,
        stdout=subprocess.PIPE,
        text=True,
    )
    received: dict[str, object] = {}
    rclpy.init()
    try:
        assert child.stdout.readline().strip() == "READY"
        node = Node("sample_listener")
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        for topic, make in ALL.items():
            node.create_subscription(
                type(make()),
                f"/samples/{topic}",
                lambda m, t=topic: received.setdefault(t, m),
                qos,
            )
        deadline = time.monotonic() + 30.0
        while len(received) < len(ALL) and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.1)
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
        child.terminate()
        child.wait(timeout=10)
    assert sorted(received) == sorted(ALL), "some message types never arrived"
    for topic, make in ALL.items():
        # Intact means: the same CDR bytes as this process's own copy (float32
        # fields round alike on both sides, NaNs keep their bits).
        assert serialize_message(received[topic]) == serialize_message(make()), (
            f"{topic}: received {received[topic]}"
        )
