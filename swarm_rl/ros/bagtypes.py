"""Message types and QoS for writing rosbag2 bags with the `rosbags` library.

Standard ROS 2 types come from rosbags' built-in Kilted type store; any other
type (``swarm_msgs/msg/...``) is registered from the ``.msg`` file its package
installed (``share/<pkg>/msg/<Name>.msg``, found through the ament index),
so the bag carries the exact definitions and type hashes ROS uses.
"""

from __future__ import annotations

import importlib
import sys
from pathlib import Path
from typing import Any

from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
from rclpy.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy
from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability
from rosbags.interfaces import QosTime as RosbagsTime
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.base import TypesysError

_MAX_DEPTH = 32  # nesting levels of custom types followed when registering


def message_class(msgtype: str) -> Any:
    """The rclpy message class of ``pkg/msg/Name``."""
    pkg, kind, name = msgtype.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def msg_file(msgtype: str) -> Path:
    """The installed ``.msg`` definition of ``pkg/msg/Name``."""
    pkg, kind, name = msgtype.split("/")
    try:
        share = Path(get_package_share_directory(pkg))
    except (OSError, PackageNotFoundError):
        # Without AMENT_PREFIX_PATH (a plain venv): the interpreter's prefix,
        # where the interface packages are installed here.
        share = Path(sys.prefix) / "share" / pkg
    return share / kind / f"{name}.msg"


class TypeStore:
    """A rosbags type store that learns unknown types from their installed ``.msg`` files."""

    def __init__(self) -> None:
        self.store = get_typestore(Stores.ROS2_KILTED)

    def ensure(self, msgtype: str) -> None:
        """Make `msgtype` and every type it nests known; TypesysError if one is missing."""
        for _ in range(_MAX_DEPTH):
            try:
                self.store.generate_msgdef(msgtype, ros_version=2)
                return
            except TypesysError as error:
                missing = _missing_type(str(error), msgtype, self.store)
                self.store.register(get_types_from_msg(msg_file(missing).read_text(), missing))
        raise TypesysError(f"{msgtype}: nesting deeper than {_MAX_DEPTH} levels")


def _missing_type(message: str, msgtype: str, store: Any) -> str:
    # rosbags names the unknown type in its error text; fall back to the
    # requested type itself when that is the unknown one.
    if msgtype not in store.fielddefs:
        return msgtype
    for word in message.replace('"', " ").replace("'", " ").split():
        if word.count("/") == 2 and word not in store.fielddefs:
            return word
    raise TypesysError(message)


def _time(duration: Any) -> RosbagsTime:
    nanos = duration.nanoseconds
    if nanos >= 2**63 - 1:  # "infinite" in rclpy
        return RosbagsTime(2147483647, 4294967295)
    return RosbagsTime(nanos // 1_000_000_000, nanos % 1_000_000_000)


def bag_qos(profile: Any) -> Qos:
    """A rclpy QoSProfile as rosbags metadata (the publisher's offered QoS)."""
    return Qos(
        history=QosHistory.KEEP_ALL
        if profile.history == HistoryPolicy.KEEP_ALL
        else QosHistory.KEEP_LAST,
        depth=profile.depth,
        reliability=QosReliability.BEST_EFFORT
        if profile.reliability == ReliabilityPolicy.BEST_EFFORT
        else QosReliability.RELIABLE,
        durability=QosDurability.TRANSIENT_LOCAL
        if profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
        else QosDurability.VOLATILE,
        deadline=_time(profile.deadline),
        lifespan=_time(profile.lifespan),
        liveliness=QosLiveliness.AUTOMATIC,
        liveliness_lease_duration=_time(profile.liveliness_lease_duration),
        avoid_ros_namespace_conventions=False,
    )
