"""The recorder's bag: complete after a mid-run SIGINT, read by libraries that did not write it.

The recorder is stopped while the world is still running, so the bag is
closed by its SIGINT handling, not by the end of the run.
"""

from __future__ import annotations

import json
import signal
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from swarm_contracts.provenance import code_version
from swarm_rl.ros.processes import Group, child_environment, executable

pytestmark = pytest.mark.ros
ROBOTS = 3


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    logs = tmp_path_factory.mktemp("bag")
    group = Group(logs, child_environment())
    py = sys.executable
    try:
        out = logs / "bag"
        group.start("recorder", [py, executable("swarm_rl", "recorder"), "--out", str(out),
                                 "--robots", str(ROBOTS)])  # fmt: skip
        group.start("c", [py, executable("swarm_rl", "controller"), "--robots", f"0-{ROBOTS - 1}"])
        group.start("arena", [py, executable("sim_world", "arena"), "--robots", str(ROBOTS),
                              "--ros-args", "-p", "arena.recorders:=1"])  # fmt: skip
        arena_log = logs / "arena.log"
        deadline = time.monotonic() + 90
        # Waits on the arena's log: the only sign from another process that ticks run.
        while "running" not in arena_log.read_text():
            assert time.monotonic() < deadline, arena_log.read_text()
            assert group.procs["arena"].poll() is None, arena_log.read_text()
            time.sleep(0.1)
        time.sleep(2.0)  # let it record a few hundred ticks
        group.procs["recorder"].send_signal(signal.SIGINT)
        assert group.wait("recorder", timeout=30) == 0, (logs / "recorder.log").read_text()
        assert group.procs["arena"].poll() is None, "the world must outlive the recorder"
    finally:
        group.stop_all(10.0)
    (logs / "exit_codes.json").write_text(json.dumps(group.exit_codes()))
    return out


def test_sigint_stops_every_node_cleanly(bag: Path) -> None:
    codes = json.loads((bag.parent / "exit_codes.json").read_text())
    assert codes == {"recorder": 0, "c": 0, "arena": 0}
    assert "stopped (SIGINT)" in (bag.parent / "arena.log").read_text()


def _metadata(bag: Path) -> dict:
    return yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]


def test_bag_is_mcap_with_metadata_and_every_topic(bag: Path) -> None:
    info = _metadata(bag)
    assert info["storage_identifier"] == "mcap" and info["version"] == 9
    topics = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    expected = {"/clock", "/world/events", "/world/markers", "/world/status"}
    expected |= {f"/robot_{i}/{n}" for i in range(ROBOTS) for n in ("observation", "command")}
    expected |= {"/tf", "/tf_static", "/diagnostics"}  # the standard ones (issue 13)
    expected |= {f"/robot_{i}/{n}" for i in range(ROBOTS) for n in ("scan", "odom")}
    assert expected <= topics.keys()
    assert topics["/clock"]["message_count"] > 50
    assert topics["/robot_0/observation"]["topic_metadata"]["serialization_format"] == "cdr"
    # provenance: the code version that made the run (the checkout's commit here)
    version = info["custom_data"]["swarm_rl.code_version"]
    assert version.split("+")[0] == code_version().split("+")[0] and len(version) >= 12
    # and the settings, hashed as results rows hash them (config_hash)
    from sim_world import load_world_config
    from swarm_contracts.provenance import settings_hash
    from swarm_rl.config import load_robot_config

    expected_hash = settings_hash(load_world_config(None, "arena1"), load_robot_config())
    assert info["custom_data"]["swarm_rl.settings_hash"] == expected_hash


def test_type_hashes_equal_the_ones_ros_generated(bag: Path) -> None:
    shared = Path(sys.prefix) / "share" / "swarm_msgs" / "msg"
    for entry in _metadata(bag)["topics_with_message_count"]:
        meta = entry["topic_metadata"]
        if not meta["type"].startswith("swarm_msgs/"):
            continue
        generated = json.loads((shared / f"{meta['type'].split('/')[-1]}.json").read_text())
        assert meta["type_description_hash"] == generated["type_hashes"][0]["hash_string"]


def test_every_message_deserialises_with_rosbags(bag: Path) -> None:
    from rosbags.highlevel import AnyReader

    counted: dict[str, int] = {}
    with AnyReader([bag]) as reader:
        for connection, _, raw in reader.messages():
            msg = reader.deserialize(raw, connection.msgtype)
            assert msg.__msgtype__ == connection.msgtype
            counted[connection.topic] = counted.get(connection.topic, 0) + 1
    # a topic may have no message yet (a robot that began no stage in 2 s)
    topics = _metadata(bag)["topics_with_message_count"]
    listed = {t["topic_metadata"]["name"]: t["message_count"]
              for t in topics if t["message_count"]}  # fmt: skip
    assert counted == listed


def test_every_message_deserialises_with_mcap_ros2(bag: Path) -> None:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    counted: dict[str, int] = {}
    ticks: dict[str, list[int]] = {}
    (mcap_file,) = bag.glob("*.mcap")
    with mcap_file.open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        assert reader.get_summary() is not None, "no summary section: the bag was not closed"
        for schema, channel, _, decoded in reader.iter_decoded_messages():
            assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
            counted[channel.topic] = counted.get(channel.topic, 0) + 1
            if channel.topic.endswith("/observation") or channel.topic == "/world/events":
                ticks.setdefault(channel.topic, []).append(decoded.tick)
    # a topic may have no message yet (a robot that began no stage in 2 s)
    topics = _metadata(bag)["topics_with_message_count"]
    listed = {t["topic_metadata"]["name"]: t["message_count"]
              for t in topics if t["message_count"]}  # fmt: skip
    assert counted == listed
    # Recorded from tick 0 on, none lost, in order:
    for topic, seen in ticks.items():
        assert seen == list(range(len(seen))), topic


def test_bag_cli_summary_plots_and_render(bag: Path, tmp_path: Path) -> None:
    import subprocess

    def cli(*args: str) -> str:
        argv = [sys.executable, "-m", "swarm_harness.bag", *args]
        done = subprocess.run(
            argv, env=child_environment(), capture_output=True, text=True, timeout=120
        )
        assert done.returncode == 0, done.stderr
        return done.stdout

    figures = json.loads(cli("summary", str(bag), "--json"))
    info = _metadata(bag)
    assert sum(t["count"] for t in figures["topics"].values()) == info["message_count"]
    assert figures["robots"] == ROBOTS
    # Stopped mid-run, the bag may end inside a tick: only its last tick may miss robots.
    from swarm_harness.bag.reader import read_run

    run = read_run(bag)
    assert figures["missing_observations"] == int(np.isnan(run.pose[-1, :, 0]).sum()) < ROBOTS
    assert not np.isnan(run.pose[:-1]).any()
    assert figures["ticks"] == figures["topics"]["/robot_0/observation"]["count"]
    assert "delivered" in cli("summary", str(bag))
    written = cli("plots", str(bag), "--out", str(tmp_path / "plots")).split()
    assert sorted(Path(p).name for p in written) == ["pucks.png", "stages.png", "votes.png"]
    cli("render", str(bag), "--out", str(tmp_path / "sheet.png"), "--panels", "4")
    for path in [*written, tmp_path / "sheet.png"]:
        assert Path(path).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bag_cli_rejects_a_directory_without_a_bag(tmp_path: Path) -> None:
    import subprocess

    done = subprocess.run([sys.executable, "-m", "swarm_harness.bag", "summary", str(tmp_path)],
                          env=child_environment(), capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 2 and "no rosbag2 bag here" in done.stderr


def test_vote_counts_keep_only_the_learners_that_saw_a_robot() -> None:
    from swarm_harness.bag.plots import vote_counts
    from swarm_harness.bag.reader import Decisions, Run

    votes = np.array([[0, 1, 2, 3, 4, 5, 6, 7], [5, 1, 2, 3, 4, 6, 6, 7]])
    state = np.zeros((2, 8), dtype=np.int64)
    state[0, 0] = 1  # stage 0: sensor 0 blocked, voted 0
    state[1, 0] = 1  # stage 1: sensors 0 and 5 blocked, voted 5 and 6
    state[1, 5] = 1
    empty = np.zeros(2)
    d = Decisions(
        tick=np.arange(2), stage=np.arange(2), action=np.zeros(2, int), votes=votes,
        sensor_state=state, previous_valid=np.zeros(2, bool), previous_reward=empty,
        previous_collision_time=empty, previous_productive_time=empty,
    )  # fmt: skip
    run = Run.__new__(Run)
    run.decisions = {0: d}
    counts = vote_counts(run)
    expected = np.zeros((8, 8), dtype=np.int64)
    expected[0, 0] = expected[0, 5] = expected[5, 6] = 1
    np.testing.assert_array_equal(counts, expected)


def test_offered_qos_is_recorded_for_topics_seen_before_their_publisher(tmp_path: Path) -> None:
    # The controller subscribes to /clock and its observations before the arena
    # publishes them: those topics are in the graph with no publisher, and a
    # recorder subscribing then had no offered QoS to write into metadata.yaml.
    group = Group(tmp_path, child_environment())
    exe = executable
    try:
        group.start("recorder", [sys.executable, exe("swarm_rl", "recorder"), "--out",
                                 str(tmp_path / "bag"), "--robots", "1"])  # fmt: skip
        group.start("c0", [sys.executable, exe("swarm_rl", "controller"), "--robot-id", "0"])
        log = tmp_path / "recorder.log"
        deadline = time.monotonic() + 60
        while "recording /robot_0/command" not in log.read_text():  # the controller is seen
            assert time.monotonic() < deadline, log.read_text()
            time.sleep(0.05)
        # let the recorder look at the graph (every 0.1 s) while only the controller is there
        time.sleep(1.0)
        arena = [exe("sim_world", "arena"), "--robots", "1", "--duration", "2"]
        group.start("arena", [sys.executable, *arena, "--ros-args", "-p", "arena.recorders:=1"])
        assert group.wait("arena", timeout=120) == 0, (tmp_path / "arena.log").read_text()
    finally:
        group.stop_all(10.0)
    info = yaml.safe_load((tmp_path / "bag" / "metadata.yaml").read_text())
    topics = info["rosbag2_bagfile_information"]["topics_with_message_count"]
    empty = [t["topic_metadata"]["name"] for t in topics if not t["topic_metadata"][
        "offered_qos_profiles"]]  # fmt: skip
    # 7, the handshake's 3 (/swarm/...) and the standard 5 (scan, odom, /tf, /tf_static,
    # /diagnostics)
    assert len(topics) == 15 and empty == [], empty


def test_a_recorders_bag_cut_off_mid_write_is_recovered(bag: Path, tmp_path: Path) -> None:
    from swarm_harness.bag.reader import read_run
    from swarm_harness.bag.recover import recover

    (mcap,) = bag.glob("*.mcap")
    data = mcap.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) * 7 // 10])  # as a recorder killed mid-write leaves it
    result = recover(cut, tmp_path / "new")
    assert not result.complete and result.messages["/clock"] > 10
    run = read_run(tmp_path / "new")  # this project's own reader opens it again
    assert run.counts["/clock"] == result.messages["/clock"]
