"""Signals to the launcher: every process it started stops, the recorder last, nothing is lost.

SIGTERM, SIGINT and SIGHUP stop a run cleanly (a complete bag and summary),
whether or not the launcher re-ran itself in a network namespace; a second
signal kills every process; a launcher killed with SIGKILL leaves no orphans
(its children get SIGTERM from the kernel, `swarm_contracts.ros.lifeline`).
"""

from __future__ import annotations

import json
import os
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from proctree import alive, descendants

from swarm_harness.bag.reader import read_run
from swarm_rl.ros.processes import child_environment

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def cleanup():
    """A dict to put started processes in; any still running at the end is killed."""
    started: dict[int, str] = {}
    yield started
    for pid in alive(started):  # a failed test must not leave a swarm behind
        os.kill(pid, signal.SIGKILL)


def _wait_for(predicate, timeout: float, what: str) -> None:
    # Polls files and /proc, written by other processes: nothing else to wait on.
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, f"timed out after {timeout} s waiting for {what}"
        time.sleep(0.1)


def _launch(out: Path, namespaced: bool) -> subprocess.Popen:
    argv = [sys.executable, "-m", "launch_scripts.swarm", "--robots", "2", "--duration",
            "600", "--out", str(out), "--quiet"]  # fmt: skip
    if namespaced:
        # a second interface (an idle bridge, no ports) makes the launcher re-run
        # itself in a namespace of its own, with unshare
        script = f"ip link set lo up && ip link add br0 type bridge && exec {shlex.join(argv)}"
        argv = ["unshare", "--net", "bash", "-c", script]
    launcher = subprocess.Popen(
        argv, cwd=ROOT, env=child_environment(), start_new_session=True,
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    arena_log = out / "logs" / "arena.log"
    try:
        _wait_for(lambda: arena_log.is_file() and "t = 60 of" in arena_log.read_text(),
                  120, "the run to be underway")  # fmt: skip
    except AssertionError:
        launcher.kill()
        raise AssertionError(launcher.communicate()[0]) from None
    return launcher


def _skip_unless_namespaces(namespaced: bool) -> None:
    if namespaced and (os.geteuid() != 0 or subprocess.run(["which", "unshare"]).returncode):
        pytest.skip("needs root and unshare to make a namespace with a second interface")


def _check_complete(out: Path, why: str) -> None:
    summary = json.loads((out / "arena_summary.json").read_text())
    assert summary["stopped"] == "SIGINT", summary  # from the launcher
    assert (out / "summary.json").is_file(), "no summary of the bag"
    run = read_run(out / "bag", robots=2)
    assert len(run.command_ticks[0]) >= 600, why


@pytest.mark.parametrize("namespaced", [False, True], ids=["direct", "re-run"])
@pytest.mark.parametrize(
    "signum", [signal.SIGTERM, signal.SIGINT, signal.SIGHUP], ids=lambda s: s.name
)
def test_a_signal_stops_every_process_and_leaves_a_complete_bag(
    tmp_path: Path, signum: int, namespaced: bool, cleanup: dict[int, str]
) -> None:
    _skip_unless_namespaces(namespaced)
    out = tmp_path / "run"
    launcher = _launch(out, namespaced)
    started = descendants(launcher.pid)
    cleanup.update(started)
    assert len(started) >= 4, started  # recorder, two controllers, arena
    launcher.send_signal(signum)
    output = launcher.communicate(timeout=60)[0]
    assert launcher.returncode == 128 + signum, output
    assert alive(started) == [], output
    _check_complete(out, output)
    assert "Traceback" not in output, output


@pytest.mark.parametrize("namespaced", [False, True], ids=["direct", "re-run"])
def test_a_launcher_killed_with_sigkill_leaves_no_orphans(
    tmp_path: Path, namespaced: bool, cleanup: dict[int, str]
) -> None:
    _skip_unless_namespaces(namespaced)
    out = tmp_path / "run"
    launcher = _launch(out, namespaced)
    started = descendants(launcher.pid)
    cleanup.update(started)
    launcher.kill()
    launcher.communicate(timeout=10)
    # each child stopped on SIGTERM from the kernel; STOP_DEADLINE (20 s) bounds it
    _wait_for(lambda: not alive(started), 30, f"the orphans {alive(started)} to stop")
    assert (out / "bag" / "metadata.yaml").is_file(), "the recorder did not close its bag"


def test_the_outer_launcher_says_when_the_inner_one_is_killed(
    tmp_path: Path, cleanup: dict[int, str]
) -> None:
    # issue 25: the outer launcher exited 247 without a word
    _skip_unless_namespaces(True)
    launcher = _launch(tmp_path / "run", namespaced=True)
    started = descendants(launcher.pid)
    cleanup.update(started)
    command = {pid: Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0") for pid in started}
    (inner,) = [
        pid for pid, argv in command.items() if argv[1:3] == [b"-m", b"launch_scripts.swarm"]
    ]
    os.kill(inner, signal.SIGKILL)
    output = launcher.communicate(timeout=60)[0]
    assert launcher.returncode == 128 + signal.SIGKILL, output
    lines = [line for line in output.splitlines() if "was killed by" in line]
    assert len(lines) == 1 and "Killed" in lines[0] and "bag recover" in lines[0], output
    _wait_for(lambda: not alive(started), 30, f"the orphans {alive(started)} to stop")


def test_a_second_signal_kills_what_does_not_stop(tmp_path: Path, cleanup: dict[int, str]) -> None:
    out = tmp_path / "run"
    launcher = _launch(out, namespaced=False)
    started = descendants(launcher.pid)
    cleanup.update(started)
    frozen = next(
        pid for pid in started if "controller" in Path(f"/proc/{pid}/cmdline").read_text()
    )
    os.kill(frozen, signal.SIGSTOP)  # cannot act on SIGINT: the launcher would wait 10 s
    launcher.send_signal(signal.SIGTERM)
    with pytest.raises(subprocess.TimeoutExpired):
        launcher.wait(timeout=2)
    again = time.monotonic()
    launcher.send_signal(signal.SIGTERM)
    output = launcher.communicate(timeout=30)[0]
    assert time.monotonic() - again < 5, output
    assert launcher.returncode == 128 + signal.SIGTERM, output
    assert "SIGTERM again: killing every process" in output
    assert alive(started) == [], output


def test_a_child_whose_parent_is_already_gone_stops_at_once() -> None:
    # the launcher died before the child could ask for the parent-death signal
    env = child_environment() | {"SWARM_PARENT_PID": "1"}  # not its parent
    script = (
        "from swarm_contracts.ros import lifeline; import time\n"
        "lifeline.follow_parent(); time.sleep(60)\n"
    )
    done = subprocess.run([sys.executable, "-c", script], env=env, timeout=30, check=False)
    assert done.returncode == -signal.SIGTERM


def test_a_node_that_cannot_stop_gives_up_after_the_stop_deadline() -> None:
    script = (
        "import os, signal, time\n"
        "from swarm_contracts.ros import runtime\n"
        "runtime.STOP_DEADLINE = 1.0\n"
        "runtime.StopFlag().install()\n"
        "os.kill(os.getpid(), signal.SIGTERM)\n"
        "time.sleep(60)  # hung: never looks at the flag\n"
    )
    started = time.monotonic()
    done = subprocess.run(
        [sys.executable, "-c", script], env=child_environment(), capture_output=True,
        text=True, timeout=30, check=False,
    )  # fmt: skip
    assert done.returncode == 1 and time.monotonic() - started < 20, done.stderr
    assert "not stopped 1 s after SIGTERM: exiting" in done.stderr


TEARDOWN_HANGS = """
import sys, threading, time
from swarm_contracts.ros import runtime
runtime.TEARDOWN_DEADLINE = 0.5

class Hanging:  # an executor whose shutdown never returns, as rclpy's now and then does
    def shutdown(self, timeout_sec=None):
        threading.Event().wait()

runtime.finish(Hanging(), 3)
print("finish returned")
"""


def test_a_hung_rclpy_teardown_ends_the_process_with_its_status() -> None:
    # seen once in 32 controller stops: the launcher's 10 s grace ran out and it
    # killed the controller (status -9, "ignored SIGINT"); finish gives up after
    # TEARDOWN_DEADLINE and exits with the status the node meant to exit with
    done = subprocess.run([sys.executable, "-c", TEARDOWN_HANGS], env=child_environment(),
                          capture_output=True, text=True, timeout=60)  # fmt: skip
    assert done.returncode == 3, done.stdout + done.stderr
    assert "finish returned" not in done.stdout
    assert "teardown did not return in 0.5 s" in done.stderr, done.stderr


GIL_HELD = """
import ctypes
from swarm_contracts.ros import runtime
runtime.TEARDOWN_DEADLINE, runtime.GIL_GRACE = 0.5, 0.5

class Hanging:  # a teardown stuck in C with the GIL held (Fast DDS's, issue 25)
    def shutdown(self, timeout_sec=None):
        ctypes.PyDLL(None).sleep(120)  # a PyDLL call keeps the GIL: no Python thread runs

runtime.finish(Hanging(), 3)
print("finish returned")
"""


def test_a_teardown_hung_with_the_gil_held_still_ends_and_shows_where() -> None:
    # the Python timer of the test above never runs here; faulthandler's C thread does
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-c", GIL_HELD], env=child_environment(),
                          capture_output=True, text=True, timeout=60)  # fmt: skip
    assert time.monotonic() - start < 60
    assert done.returncode == 1, done.stdout + done.stderr
    assert "finish returned" not in done.stdout
    assert "Timeout (0:00:01)!" in done.stderr, done.stderr
    assert "in shutdown" in done.stderr and "in finish" in done.stderr, done.stderr
