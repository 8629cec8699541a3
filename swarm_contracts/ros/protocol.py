"""The handshake's protocol version: what every node announces and the arena checks."""

from __future__ import annotations

from swarm_msgs.msg import Announce

PROTOCOL = Announce.PROTOCOL_VERSION
"""Nodes of different versions refuse each other (``swarm_msgs/Announce``)."""
