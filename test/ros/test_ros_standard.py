"""The standard interfaces: scan, odom, /tf, cmd_vel and /diagnostics (issue 13, items 1 and 2)."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from sim_world import load_world_config
from sim_world.ros import standard
from swarm_rl.ros.processes import Group, child_environment, executable

ROOT = Path(__file__).resolve().parents[2]


def test_scan_ranges_are_from_the_centre_and_never_below_range_min() -> None:
    config = load_world_config(None, "arena1")
    low, high = standard.scan_limits(config)
    radius = config.body_radius
    assert low == pytest.approx(radius) and high == pytest.approx(radius + 0.255)
    ranges = standard.scan_ranges(np.array([0.0, 0.1, np.inf, -0.001, 0.255, 0, 0, 0]), config)
    assert ranges[1] == pytest.approx(0.1 + radius) and ranges[2] == np.inf
    assert ranges.min() >= low and ranges[4] == pytest.approx(high)
    clamped = config.model_copy(
        update={"sensor": config.sensor.model_copy(update={"clamp_below_min": True})}
    )
    assert standard.scan_limits(clamped)[0] == pytest.approx(radius + 0.07)


def test_body_velocity_and_quaternion() -> None:
    before = np.array([[0.5, 0.5, math.pi / 2], [0.2, 0.2, math.pi - 0.05]])
    after = np.array([[0.5, 0.51, math.pi / 2], [0.2, 0.2, -math.pi + 0.05]])
    v = standard.body_velocity(before, after, 0.1)
    np.testing.assert_allclose(v[0], [0.1, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(v[1], [0.0, 0.0, 1.0], atol=1e-9)  # across the +-pi seam
    z, w = standard.quaternion_z(1.0)
    assert 2 * math.atan2(z, w) == pytest.approx(1.0)


def test_diagnostics_carry_every_counter_of_the_status() -> None:
    status = {"time": 12.5, "ticks": 125, "robots": 2, "mode": "lockstep", "final": False,
              "delivered_total": 3, "absent": [1], "faults": {"timeout": 1, "late": 2},
              "faults_per_robot": {"1": {"timeout": 1, "late": 2}}, "duplicated": [],
              "run": "00ab"}  # fmt: skip
    msg = standard.diagnostics(status, 12.5)
    run, robot0, robot1 = msg.status
    values = {kv.key: kv.value for kv in run.values}
    assert values["ticks"] == "125" and values["delivered_total"] == "3"
    assert values["time"] == "12.5" and values["absent"] == "1" and values["final"] == "0"
    assert values["faults.timeout"] == "1" and values["faults.late"] == "2"
    assert values["run"] == "00ab" and values["mode"] == "lockstep"
    assert run.level == run.WARN and robot0.level == robot0.OK and robot1.level == robot1.WARN
    assert {kv.key: kv.value for kv in robot1.values} == {"absent": "1", "timeout": "1",
                                                          "late": "2"}  # fmt: skip
    assert msg.header.stamp.sec == 12 and msg.header.stamp.nanosec == 500_000_000


def test_the_patched_bytes_are_the_same_messages_as_rclpy_builds() -> None:
    # Compared as decoded messages and by length: CDR padding bytes are not
    # defined (rclpy's serializer leaves whatever its buffer held there).
    from builtin_interfaces.msg import Time
    from nav_msgs.msg import Odometry
    from rclpy.serialization import deserialize_message, serialize_message
    from sensor_msgs.msg import LaserScan
    from tf2_msgs.msg import TFMessage

    def same(data: bytes, reference, kind) -> bool:
        expected = serialize_message(reference)  # float32 fields rounded as on the wire
        return len(data) == len(expected) and deserialize_message(
            data, kind
        ) == deserialize_message(expected, kind)

    config = load_world_config(None, "arena1")
    robots = 12  # robot_10 and robot_11: longer frame ids, other padding
    templates = standard.Templates(config, robots)
    rng = np.random.default_rng(5)
    for sec, ns in ((0, 0), (12, 300_000_000), (86_399, 999_999_999)):
        time = Time(sec=sec, nanosec=ns)
        poses = [tuple(rng.normal(size=4).tolist()) for _ in range(robots)]
        for i in range(robots):
            ranges = rng.uniform(0.03, 0.3, 8)
            ranges[rng.integers(8)] = np.inf
            scan = standard.scan_message(i, config, ranges, time)
            assert same(templates.scan(i, ranges, sec, ns), scan, LaserScan)
            twist = tuple(rng.normal(size=3).tolist())
            odom = standard.odometry_message(i, poses[i], twist, time)
            assert same(templates.odom(i, poses[i], twist, sec, ns), odom, Odometry)
        tf = standard.tf_message(poses, [time] * robots)
        assert same(templates.transforms(poses, sec, ns), tf, TFMessage)


def test_the_vendored_tf2_msgs_has_ros_type_hash() -> None:
    import tf2_msgs
    from rosbags.typesys import Stores, get_typestore

    shared = Path(tf2_msgs.__file__).resolve()
    description = next(
        p / "share" / "tf2_msgs" / "msg" / "TFMessage.json"
        for p in [Path(sys.prefix), *shared.parents]
        if (p / "share" / "tf2_msgs" / "msg" / "TFMessage.json").is_file()
    )
    generated = json.loads(description.read_text())["type_hashes"][0]["hash_string"]
    assert generated == get_typestore(Stores.ROS2_KILTED).hash_rihs01("tf2_msgs/msg/TFMessage")


# ---- through DDS -------------------------------------------------------------------------
CLIENT = Path(__file__).resolve().parents[1] / "support" / "standard_client.py"


@pytest.mark.ros
def test_an_outside_client_with_standard_types_only_drives_robot_0(tmp_path: Path) -> None:
    group = Group(tmp_path, child_environment())
    outside = Group(tmp_path, _standard_only_env())
    arena = [sys.executable, executable("sim_world", "arena"), "--robots", "2", "--mode",
             "realtime", "--seed", "3", "--ros-args", "-p", "arena.wait_for_controllers:=false",
             "-p", "arena.command_timeout:=0.3", "-p", "arena.status_period:=0.5"]  # fmt: skip
    try:
        group.start("arena", arena)
        outside.start("client", [sys.executable, str(CLIENT)])
        assert outside.wait("client", timeout=120) == 0, (tmp_path / "client.log").read_text()
    finally:
        outside.stop_all(10.0)
        group.stop_all(10.0)
    out = json.loads((tmp_path / "client.log").read_text().strip().splitlines()[-1])
    assert out["modules"] == [], out  # it knew the standard types only
    x0, y0, th0 = out["start"]
    _, _, th1 = out["turned"]
    turned = (th1 - th0) % (2 * math.pi)
    assert 0.8 * 1.5 * 0.5 < turned < 0.8 * 1.5 * 1.5, out  # turned left, about as asked
    assert out["turn_rate"] == pytest.approx(0.8, abs=0.05), out
    assert out["speed"] == pytest.approx(0.1, abs=0.02), out
    xa, ya, tha = out["after_turn"]
    xd, yd, _ = out["driven"]
    heading = math.atan2(yd - ya, xd - xa)
    assert math.hypot(xd - xa, yd - ya) > 0.05, out  # it drove forward, along its heading
    assert abs((heading - tha + math.pi) % (2 * math.pi) - math.pi) < 0.2, out
    assert out["scan"]["frame"] == "robot_0/base_link" and out["scan"]["n"] == 8, out
    assert out["scan"]["angle_increment"] == pytest.approx(math.pi / 4), out
    finite = [r for r in out["scan"]["ranges"] if math.isfinite(r)]
    assert all(out["scan"]["min"] <= r <= out["scan"]["max"] for r in finite), out
    assert out["odom_frames"] == ["robot_0/odom", "robot_0/base_link"], out
    assert out["tf"] == [["robot_0/odom", "robot_0/base_link"], ["robot_1/odom",
                                                                 "robot_1/base_link"]]  # fmt: skip
    assert out["static"] == [["arena", "robot_0/odom"], ["arena", "robot_1/odom"]], out
    assert out["diagnostics"] and int(out["diagnostics"][-1]["ticks"]) > 30, out
    assert x0 != xd or y0 != yd, out


def _standard_only_env() -> dict[str, str]:
    # The client runs without the project's sources on its path: it cannot
    # import swarm_msgs' Python package from the checkout, only the venv's.
    env = child_environment()
    env.pop("PYTHONPATH", None)
    return env
