"""Bags on simulated time: log times are the ticks' simulated times (issue 13, item 3)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from swarm_rl.ros.processes import child_environment

ROOT = Path(__file__).resolve().parents[2]
DURATION = 6.0
DT = 0.1


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("simtime") / "run"
    argv = [sys.executable, "-m", "launch_scripts.swarm", "--robots", "3", "--hosted",
            "--duration", str(DURATION), "--out", str(out), "--quiet"]  # fmt: skip
    done = subprocess.run(argv, cwd=ROOT, env=child_environment(), capture_output=True,
                          text=True, timeout=300, check=False)  # fmt: skip
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return out


def test_clock_bytes_give_the_time() -> None:
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock

    from swarm_contracts.ros.stamps import stamp
    from swarm_rl.ros.recorder import clock_nanoseconds

    data = serialize_message(Clock(clock=stamp(123.4)))
    assert clock_nanoseconds(data) == 123_400_000_000


@pytest.mark.ros
def test_log_times_span_the_simulated_duration_read_with_mcap(run: Path) -> None:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    (path,) = (run / "bag").glob("*.mcap")
    times, stamped = [], []
    with path.open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _, channel, message, decoded in reader.iter_decoded_messages():
            times.append(message.log_time)
            if channel.topic == "/clock":
                clock = decoded.clock.sec * 10**9 + decoded.clock.nanosec
                assert message.log_time == clock  # a /clock is logged at its own time
            elif channel.topic.endswith("/observation") or channel.topic.endswith("/odom"):
                stamp = decoded.header.stamp.sec * 10**9 + decoded.header.stamp.nanosec
                stamped.append(stamp - message.log_time)
    span = (max(times) - min(times)) * 1e-9
    assert min(times) == 0 and DURATION - DT - 1e-6 <= span <= DURATION + 1e-6, span
    assert stamped and all(0 <= lag <= DT * 1e9 + 1 for lag in stamped)  # within one tick


@pytest.mark.ros
def test_the_bag_tools_still_read_the_run(run: Path) -> None:
    meta = yaml.safe_load((run / "bag" / "metadata.yaml").read_text())
    custom = meta["rosbag2_bagfile_information"]["custom_data"]
    assert custom["swarm_rl.log_time"] == "sim" and float(custom["swarm_rl.wall_seconds"]) > 0
    done = subprocess.run(
        [sys.executable, "-m", "swarm_harness.bag", "summary", str(run), "--json"],
        cwd=ROOT, env=child_environment(), capture_output=True, text=True, timeout=120,
        check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    figures = json.loads(done.stdout)
    assert figures["simulated_seconds"] == pytest.approx(DURATION)
    assert 0 < figures["wall_seconds"] == pytest.approx(float(custom["swarm_rl.wall_seconds"]))
