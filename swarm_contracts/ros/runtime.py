"""Process plumbing shared by every node of the run: start-up, executor, clean stop.

rclpy's own signal handlers are turned off: SIGINT, SIGTERM and SIGHUP only
set a flag, and each node's loop (`spin_once` with a short timeout, which is
how the EventsExecutor runs fastest here) checks it, finishes what it was
doing (a recorder closes its bag, a controller saves its learner) and
returns. A process still running `STOP_DEADLINE` seconds after the first
signal (hung in DDS teardown, say) exits on its own. Started by a launcher,
a node also stops when the launcher dies (`swarm_contracts.ros.lifeline`).
"""

from __future__ import annotations

import argparse
import contextlib
import faulthandler
import logging
import os
import re
import signal
import sys
import tempfile
import threading
from collections.abc import Callable, Iterator, Sequence
from types import FrameType

import rclpy
from rclpy._rclpy_pybind11 import RCLError
from rclpy.executors import Executor
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import remove_ros_args

from swarm_contracts.ros import lifeline

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
"""The signals that stop a node cleanly."""
STOP_DEADLINE = 20.0
"""Wall seconds from the first stop signal after which a process that has not exited does."""
TEARDOWN_DEADLINE = 5.0
"""Wall seconds `finish` gives rclpy's teardown before the process exits without it.

rclpy's executor shutdown or ``rclpy.shutdown()`` now and then never
returns (seen about once in 30 controller stops, 16 processes on 2 cores);
everything worth keeping is saved before `finish`, so the process then exits
with the status it would have had."""
GIL_GRACE = 2.0
"""Seconds after a deadline at which a watchdog that needs no Python ends the process.

The deadlines above are Python timers: they need the GIL, and a teardown can
hang in C++ with the GIL held (Fast DDS's ``DataWriterImpl`` destructor inside
``rcl_publisher_fini``, seen with ``py-spy dump --native``), where no Python
thread ever runs again. `faulthandler`'s watchdog is a C thread: at the
deadline plus this grace it writes every thread's Python stack to stderr and
exits with status 1."""


def _backstop(seconds: float) -> None:
    """Arm the watchdog that needs no GIL (one per process: a new one replaces the old)."""
    faulthandler.dump_traceback_later(seconds + GIL_GRACE, exit=True, file=sys.__stderr__)


def _give_up(name: str) -> None:
    os.write(2, f"[runtime] not stopped {STOP_DEADLINE:g} s after {name}: exiting\n".encode())
    os._exit(1)


class StopFlag:
    """Set by SIGINT, SIGTERM or SIGHUP (or by code); the node loops poll it."""

    def __init__(self) -> None:
        self.reason = ""

    def __bool__(self) -> bool:
        return bool(self.reason)

    def set(self, reason: str) -> None:
        """Ask every loop to stop, naming why."""
        if not self.reason:
            self.reason = reason

    def install(self) -> StopFlag:
        """Make SIGINT, SIGTERM and SIGHUP set this flag.

        Repeated signals change nothing: a Ctrl-C reaches every process of the
        terminal's group and the launcher then signals its nodes once more; a
        node that does not stop is killed by whoever started it, or gives up
        by itself `STOP_DEADLINE` seconds after the first signal.
        """

        def handler(signum: int, _frame: FrameType | None) -> None:
            if not self.reason:
                name = signal.Signals(signum).name
                watchdog = threading.Timer(STOP_DEADLINE, _give_up, (name,))
                watchdog.daemon = True
                watchdog.start()
                _backstop(STOP_DEADLINE)
            self.set(signal.Signals(signum).name)

        for signum in STOP_SIGNALS:
            signal.signal(signum, handler)
        return self


def start(argv: Sequence[str] | None, prog: str = "node") -> tuple[list[str], list[str]]:
    """Initialise rclpy without its signal handlers; split argv into (own args, ROS args).

    Returns the non-ROS arguments (without the program name) and the full
    argument list handed to rclpy (it parses ``--ros-args ...``). ROS
    arguments rcl cannot parse (bad ``-p`` quoting, a ``--params-file`` that
    is not valid) end the process with a one-line error naming `prog`, status 2.
    """
    lifeline.follow_parent(signal.SIGTERM)
    args = list(sys.argv if argv is None else argv)
    failed = None
    with _held_stderr() as held:  # rcl logs a line of its own before raising
        try:
            rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        except RCLError as error:
            held.drop()
            failed = rcl_message(error)
    if failed is not None:
        print(f"{prog}: bad ROS arguments: {failed}", file=sys.stderr)
        raise SystemExit(2)
    logging.basicConfig(level=logging.INFO, format="[%(name)s] %(levelname)s: %(message)s")
    return remove_ros_args(args)[1:], args


class _Held:
    """What C code writes to file descriptor 2 under `_held_stderr`: replayed unless dropped."""

    keep = True

    def drop(self) -> None:
        """Do not replay what was written."""
        self.keep = False


@contextlib.contextmanager
def _held_stderr() -> Iterator[_Held]:
    held = _Held()
    saved = os.dup(2)
    sys.stderr.flush()
    with tempfile.TemporaryFile() as file:
        os.dup2(file.fileno(), 2)
        try:
            yield held
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            file.seek(0)
            if held.keep:
                os.write(2, file.read())


def rcl_message(error: Exception) -> str:
    """rcl's error text on one line, without its source locations (``, at /src/x.c:12``)."""
    text = re.sub(r",? at \S+\.c:\d+", "", str(error))
    text = text.removeprefix("failed to initialize rcl: ")
    return " ".join(text.split())


def make_executor() -> Executor:
    """The executor every node uses: rclpy's EventsExecutor (fastest here, driven by spin_once)."""
    from rclpy.experimental import EventsExecutor

    return EventsExecutor()


def spin(executor: Executor, stop: StopFlag, step: Callable[[], None] | None = None) -> None:
    """Run callbacks until `stop` is set; call `step` (if given) after each wake-up."""
    while not stop:
        executor.spin_once(timeout_sec=0.1)
        if step is not None:
            step()


def finish(executor: Executor | None = None, code: int = 0) -> None:
    """Tear down the executor and rclpy (safe to call when already shut down).

    From here on the stop signals are ignored: a late one (the launcher's,
    after the terminal's) must not kill the process halfway through its
    clean exit. A teardown that has not returned after `TEARDOWN_DEADLINE`
    s ends the process with status `code` (what the caller exits with next),
    naming the hang on stderr; one that hangs with the GIL held is ended
    `GIL_GRACE` s later by `faulthandler` (its stacks on stderr, status 1).
    """
    for signum in STOP_SIGNALS:
        signal.signal(signum, signal.SIG_IGN)
    watchdog = threading.Timer(TEARDOWN_DEADLINE, _teardown_hung, (code,))
    watchdog.daemon = True
    watchdog.start()
    _backstop(TEARDOWN_DEADLINE)
    try:
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        if rclpy.ok():
            rclpy.shutdown()
    finally:
        watchdog.cancel()
        faulthandler.cancel_dump_traceback_later()


def _teardown_hung(code: int) -> None:
    line = (f"[runtime] rclpy's teardown did not return in {TEARDOWN_DEADLINE:g} s "
            f"(everything was saved before it): exiting with status {code}\n")  # fmt: skip
    os.write(2, line.encode())
    os._exit(code)


def abort(executor: Executor | None, code: int) -> None:
    """Exit now with status `code`: for a run that could not start (nothing to save).

    rclpy's teardown gets `TEARDOWN_DEADLINE` s (`finish`); then the process
    exits without running Python's finalisers.
    """
    finish(executor, code)
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def parser(prog: str, description: str) -> argparse.ArgumentParser:
    """An argument parser whose help mentions the ROS arguments it also accepts."""
    return argparse.ArgumentParser(
        prog=prog,
        description=description,
        epilog="ROS arguments (--ros-args -p name:=value, --params-file FILE, -r ...) "
        "are accepted after the options.",
    )
