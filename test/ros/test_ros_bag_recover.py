"""`python -m swarm_harness.bag recover`: a readable bag from a truncated MCAP file.

The bags are written by rosbags, cut off as a recorder killed mid-write leaves
them, recovered, and read back by the mcap library (which wrote neither).
"""

from __future__ import annotations

import hashlib
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from swarm_harness.bag.reader import BagError
from swarm_harness.bag.recover import recover

STORE = get_typestore(Stores.ROS2_KILTED)
MESSAGES = 4000


def write_bag(path: Path, messages: int = MESSAGES) -> list[tuple[str, int, bytes]]:
    """A two-topic bag of `messages` messages; returns (topic, log time, CDR) in order."""
    string, twist = STORE.types["std_msgs/msg/String"], STORE.types["geometry_msgs/msg/Twist"]
    vector = STORE.types["geometry_msgs/msg/Vector3"]
    writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    chatter = writer.add_connection("/chatter", "std_msgs/msg/String", typestore=STORE)
    command = writer.add_connection("/cmd_vel", "geometry_msgs/msg/Twist", typestore=STORE)
    written = []
    for i in range(messages):
        if i % 3:
            msg, kind, conn = string(data=f"message {i} " * 10), "std_msgs/msg/String", chatter
        else:
            v = vector(x=float(i), y=0.0, z=0.0)
            msg, kind, conn = twist(linear=v, angular=v), "geometry_msgs/msg/Twist", command
        data = bytes(STORE.serialize_cdr(msg, kind))
        writer.write(conn, 1000 * i, data)
        written.append((conn.topic, 1000 * i, data))
    writer.close()
    return written


def read_back(bag: Path) -> list[tuple[str, int, bytes]]:
    """Every message of `bag` through the mcap library's indexed reader (which needs the
    summary and index), each also decoded by mcap_ros2 from the stored definitions."""
    (path,) = bag.glob("*.mcap")
    with open(path, "rb") as handle:
        reader = make_reader(handle, decoder_factories=[DecoderFactory()])
        out = [(c.topic, m.log_time, bytes(m.data)) for _, c, m in reader.iter_messages()]
        decoded = sum(1 for *_, ros in reader.iter_decoded_messages() if ros is not None)
    assert decoded == len(out)
    return out


@pytest.fixture
def original(tmp_path: Path) -> tuple[Path, list]:
    return tmp_path / "bag", write_bag(tmp_path / "bag")


def test_a_cut_off_bag_keeps_every_complete_message_in_order(original, tmp_path: Path) -> None:
    bag, written = original
    (mcap,) = bag.glob("*.mcap")
    data = mcap.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) * 3 // 5])  # inside a chunk, no summary, no footer
    before = hashlib.sha256(cut.read_bytes()).hexdigest()
    result = recover(cut, tmp_path / "new")
    assert not result.complete
    kept = read_back(tmp_path / "new")
    # a prefix of what was written, bytes and times equal: every message whose bytes
    # lie wholly before the cut (found in the file, in order: each is unique)
    assert kept == written[: len(kept)]
    ends, start = [], 0
    for _, _, payload in written:
        start = data.index(payload, start)
        ends.append(start + len(payload))
    whole = sum(end <= len(data) * 3 // 5 for end in ends)
    assert len(kept) == whole and 0 < whole < MESSAGES
    assert result.messages == {
        "/chatter": sum(t == "/chatter" for t, _, _ in kept),
        "/cmd_vel": sum(t == "/cmd_vel" for t, _, _ in kept),
    }
    info = yaml.safe_load((tmp_path / "new" / "metadata.yaml").read_text())
    meta = info["rosbag2_bagfile_information"]
    assert meta["message_count"] == len(kept)
    assert meta["custom_data"]["swarm_rl.recovered_from"] == str(cut)
    assert hashlib.sha256(cut.read_bytes()).hexdigest() == before  # only read


def test_a_whole_bag_is_copied_whole(original, tmp_path: Path) -> None:
    bag, written = original
    result = recover(bag, tmp_path / "copy")
    assert result.complete and read_back(tmp_path / "copy") == written


def test_bad_input_is_one_line_and_loses_nothing(original, tmp_path: Path, source_env) -> None:
    bag, _ = original
    (tmp_path / "taken").mkdir()
    with pytest.raises(BagError, match="already exists"):
        recover(bag, tmp_path / "taken")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not a bag at all")
    with pytest.raises(BagError, match="not an MCAP file"):
        recover(junk, tmp_path / "out")
    command = [sys.executable, "-m", "swarm_harness.bag", "recover", str(junk), "--out", "x"]
    done = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path, env=source_env)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()


def test_a_bag_file_that_never_ends_is_refused_not_read(tmp_path: Path) -> None:
    # issue 25: a bag whose .mcap was a link to an endless device took 22.8 GB of memory
    for device in ("/dev/zero", "/dev/urandom"):
        bag = tmp_path / Path(device).name
        bag.mkdir()
        (bag / "run_0.mcap").symlink_to(device)
        with pytest.raises(BagError, match="not a regular file"):
            recover(bag, tmp_path / f"out_{bag.name}")
        assert not (tmp_path / f"out_{bag.name}").exists()


def test_recovery_reads_one_record_at_a_time(tmp_path: Path, monkeypatch) -> None:
    # memory bounded by a record, not the file: the largest single read is one chunk
    import builtins

    bag = tmp_path / "bag"
    written = write_bag(bag, 6 * MESSAGES)  # a few chunks
    (path,) = bag.glob("*.mcap")
    reads: list[int] = []
    real_open = builtins.open

    class Counting:
        def __init__(self, handle):
            self.handle = handle

        def read(self, n=-1):
            data = self.handle.read(n)
            reads.append(len(data))
            return data

        def __getattr__(self, name):
            return getattr(self.handle, name)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.handle.close()

    def counting_open(file, mode="r", *args, **kwargs):
        handle = real_open(file, mode, *args, **kwargs)
        return Counting(handle) if Path(file) == path and "b" in mode else handle

    monkeypatch.setattr(builtins, "open", counting_open)
    kept = recover(bag, tmp_path / "out")
    monkeypatch.undo()
    assert sum(kept.messages.values()) == len(written)
    assert len(reads) > 3 and max(reads) < path.stat().st_size / 2, reads


def test_the_command_line_reports_what_it_kept(original, tmp_path: Path, source_env) -> None:
    bag, _ = original
    command = [sys.executable, "-m", "swarm_harness.bag", "recover", str(bag), "--out", "new"]
    done = subprocess.run(
        command, capture_output=True, text=True, cwd=tmp_path, env=source_env, check=True
    )
    assert f"{MESSAGES} messages kept from a complete file" in done.stdout
