"""Child process of the DDS round-trip test: publishes every sample message until killed.

Run as ``python test/support/publish_samples.py``; prints READY once its
publishers exist.
"""

from __future__ import annotations

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sample_messages import ALL

QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


def main() -> None:
    rclpy.init()
    node = Node("sample_publisher")
    publishers = {
        topic: (node.create_publisher(type(make()), f"/samples/{topic}", QOS), make)
        for topic, make in ALL.items()
    }

    def publish_all() -> None:
        for publisher, make in publishers.values():
            publisher.publish(make())

    node.create_timer(0.05, publish_all)
    print("READY", flush=True)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
