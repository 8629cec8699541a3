"""The bag tools' command line on bad input (issue 25): one line, exit 2, nothing written.

The bag is a real rosbag2 bag written by rosbags; it holds a topic but no
observations, which once made `render` end in a ValueError traceback.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    store = get_typestore(Stores.ROS2_KILTED)
    path = tmp_path_factory.mktemp("bags") / "bag"
    writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    chatter = writer.add_connection("/chatter", "std_msgs/msg/String", typestore=store)
    message = store.types["std_msgs/msg/String"](data="hello")
    writer.write(chatter, 1, bytes(store.serialize_cdr(message, "std_msgs/msg/String")))
    writer.close()
    return path


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["render", "{bag}", "--out", "{tmp}/sheet.png"], "no observations recorded"),
        (["render", "{bag}", "--out", "{tmp}/sheet.txt"], "a .png sheet or a .gif animation"),
        (["render", "{bag}", "--out", "/proc/none/sheet.gif"], "cannot create /proc/none"),
        (["plots", "{bag}", "--out", "/proc/none/plots"], "cannot create /proc/none/plots"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    bag: Path, tmp_path: Path, source_env: dict[str, str], args: list[str], says: str
) -> None:
    argv = [a.format(bag=bag, tmp=tmp_path) for a in args]
    done = subprocess.run([sys.executable, "-m", "swarm_harness.bag", *argv], env=source_env,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 2, done.stderr
    errors = [line for line in done.stderr.splitlines() if not line.startswith("usage:")]
    assert len(errors) == 1 and says in errors[0], done.stderr
    assert "Traceback" not in done.stderr
    assert list(tmp_path.iterdir()) == []
