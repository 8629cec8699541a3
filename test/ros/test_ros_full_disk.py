"""A full disk under a recorded run (issue 25): the run stops in one line, nothing written is lost.

A real 2 MB tmpfs holds the launcher's output (bag and logs), so the
recorder's writes fail with ENOSPC partway through a 4-robot run. Before,
the recorder still withdrew itself as on a clean stop and the arena ran on
unrecorded; then the arena's summary write and the launcher's log thread
ended in tracebacks. Mounting needs root (CI and tools/test.sh run as root).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from swarm_harness.bag.recover import recover
from swarm_rl.ros.processes import child_environment

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[2]
RECORDER_LOST_STATUS = 3  # sim_world.ros.arena's exit status when a recorder died


@pytest.fixture
def small_disk(tmp_path: Path):
    """A 2 MB tmpfs, unmounted afterwards."""
    if os.geteuid() != 0:
        pytest.fail("mounting the small tmpfs needs root (run through tools/test.sh as root)")
    where = tmp_path / "small"
    where.mkdir()
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(where)], check=True)
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], check=False)


def test_a_full_disk_stops_the_run_in_one_line_and_the_bag_recovers(
    small_disk: Path, tmp_path: Path
) -> None:
    out = small_disk / "run"
    done = subprocess.run(
        [sys.executable, "-m", "launch_scripts.swarm", "--robots", "4", "--hosted",
         "--duration", "600", "--out", str(out), "--quiet"],
        cwd=ROOT, env=child_environment() | {"ROS_DOMAIN_ID": "81"},
        capture_output=True, text=True, timeout=400,
    )  # fmt: skip
    output = done.stdout + done.stderr
    assert done.returncode == RECORDER_LOST_STATUS, output
    assert "Traceback" not in output, output
    cause = [line for line in output.splitlines() if "No space left on device" in line]
    assert any("cannot write the bag" in line for line in cause), output
    lost = [line for line in output.splitlines() if "recorder died" in line]
    assert len(lost) == 1 and "swarm_harness.bag recover" in lost[0], output
    print(output)  # what a user sees, for the test log
    recovered = recover(out / "bag", tmp_path / "recovered")
    assert sum(recovered.messages.values()) > 100 and recovered.messages["/clock"] > 10, recovered
