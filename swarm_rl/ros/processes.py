"""Process handling for launchers and tests: find executables, start, watch and stop nodes."""

from __future__ import annotations

import contextlib
import os
import shlex
import signal
import socket
import subprocess
import sys
import threading
import time
from collections import deque
from pathlib import Path
from types import FrameType
from typing import IO

from swarm_contracts.ros import lifeline

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
"""The signals that stop a run (as they stop each node, `swarm_contracts.ros.runtime`)."""

SOURCES = Path(__file__).resolve().parents[2]
"""Where this copy of the packages lives (a checkout, or site-packages): children import it."""


def network_isolated() -> bool:
    """True when loopback is the only network interface (a private namespace)."""
    # if_nameindex asks the kernel about the caller's own network namespace;
    # /sys/class/net would show the namespace that mounted sysfs instead.
    return [name for _, name in socket.if_nameindex()] == ["lo"]


def rerun_isolated(argv: list[str]) -> int:
    """Run ``python -m launch_scripts.swarm ARGV[1:]`` again in a new loopback-only namespace."""
    if os.environ.get("SWARM_ISOLATING"):  # never recurse if the check keeps failing
        raise SystemExit("[swarm] still not isolated inside the new namespace; giving up")
    inner = shlex.join([sys.executable, "-m", "launch_scripts.swarm", *argv[1:]])
    unshare = (
        ["unshare", "--net"]
        if os.geteuid() == 0
        else ["unshare", "--user", "--map-root-user", "--net"]
    )
    print(f"[swarm] starting DDS in a private network namespace ({' '.join(unshare)})", flush=True)
    env = lifeline.child_environment(child_environment()) | {"SWARM_ISOLATING": "1"}
    command = [*unshare, "bash", "-c", f"ip link set lo up && exec {inner}"]
    # unshare and bash exec: the child's PID becomes the inner launcher's. In a
    # process group of its own, a Ctrl-C on the terminal reaches it only as
    # forwarded here, once per signal (a second one escalates in there too);
    # it follows this process's death (lifeline) like any node.
    child = subprocess.Popen(command, env=env, process_group=0)

    def forward(signum: int, _frame: FrameType | None) -> None:
        child.send_signal(signum)

    for signum in STOP_SIGNALS:
        signal.signal(signum, forward)
    code = child.wait()
    if code < 0:  # killed by a signal (e.g. SIGKILL): its nodes followed it (lifeline)
        print(
            f"[swarm] the launcher in the namespace was killed by {signal.strsignal(-code)}; "
            "its nodes stop with it (the bag may need `python -m swarm_harness.bag recover`)",
            flush=True,
        )
        return 128 - code
    return code


def child_environment() -> dict[str, str]:
    """The environment of every node: these sources first on the path, the venv as ament prefix."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(SOURCES), env.get("PYTHONPATH")]))
    env.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    env["PYTHONUNBUFFERED"] = "1"
    return env


def executable(package: str, name: str) -> str:
    """``<prefix>/lib/<package>/<name>``, resolved as ``ros2 run`` does (ament index)."""
    os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        path = Path(get_package_prefix(package)) / "lib" / package / name
    except PackageNotFoundError:
        raise SystemExit(
            f"[swarm] package {package} is not installed in {sys.prefix}; run tools/setup.sh"
        ) from None
    if not os.access(path, os.X_OK):
        raise SystemExit(f"[swarm] {path} is missing or not executable; run tools/setup.sh")
    return str(path)


TAIL = 20
"""Lines of each process's output kept in memory (`Group.tail`), whatever its log can hold."""


def _pump(stream: IO[bytes], log: IO[bytes] | None, echo: bool, tail: deque[bytes]) -> None:
    # The pipe is drained to the end whatever happens to the log: a child whose
    # pipe fills up would block on its next line (a full disk must not hang a run).
    for line in iter(stream.readline, b""):
        tail.append(line)
        if log is not None:
            try:
                log.write(line)
                log.flush()
            except OSError as error:
                print(f"[swarm] cannot write {log.name}: {error.strerror}; that process's "
                      "output is dropped from here on", file=sys.stderr, flush=True)  # fmt: skip
                log = None
        if echo:
            sys.stdout.buffer.write(line)
            sys.stdout.flush()


class Group:
    """The processes of one run, each logging to ``logs/<name>.log``.

    Each child stops (SIGTERM) when the thread that started it ends with its
    process, even by SIGKILL (`swarm_contracts.ros.lifeline`): start them from the
    main thread.
    """

    def __init__(self, logs: Path, env: dict[str, str]) -> None:
        self.logs, self.env = logs, env
        self.procs: dict[str, subprocess.Popen] = {}
        self._threads: list[threading.Thread] = []
        self._tails: dict[str, deque[bytes]] = {}

    def start(self, name: str, argv: list[str], echo: bool = False) -> None:
        """Start process `name`; its output goes to its log (and to stdout with `echo`)."""
        log = (self.logs / f"{name}.log").open("wb")
        log.write(f"$ {shlex.join(argv)}\n".encode())
        proc = subprocess.Popen(
            argv,
            env=lifeline.child_environment(self.env),
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
        )
        tail = self._tails[name] = deque(maxlen=TAIL)
        thread = threading.Thread(target=_pump, args=(proc.stdout, log, echo, tail), daemon=True)
        thread.start()
        self.procs[name], self._threads = proc, [*self._threads, thread]

    def tail(self, name: str) -> list[str]:
        """The last `TAIL` lines process `name` printed (kept even when its log is not)."""
        return [line.decode(errors="replace").rstrip() for line in self._tails.get(name, ())]

    def wait(self, name: str, timeout: float | None = None) -> int:
        """Wait for process `name` to exit (at most `timeout` s); its exit code."""
        return self.procs[name].wait(timeout=timeout)

    def stop_all(
        self, grace: float, last: tuple[str, ...] = ("recorder",), signum: int = signal.SIGINT
    ) -> None:
        """SIGINT (or `signum`) every running process, those in `last` once the others are gone.

        A process still running `grace` s after its signal gets SIGKILL. The
        recorder goes last so that the bag holds everything the others sent.
        """
        first = [name for name in self.procs if name not in last]
        self._stop([name for name in first if name == "arena"], grace, signum)
        self._stop(first, grace, signum)
        self._stop([name for name in last if name in self.procs], grace, signum)
        for thread in self._threads:
            thread.join(timeout=1.0)

    def _stop(self, names: list[str], grace: float, signum: int) -> None:
        for name in names:
            if self.procs[name].poll() is None:
                self.procs[name].send_signal(signum)
        deadline = time.monotonic() + grace
        for name in names:
            proc = self.procs[name]
            try:
                proc.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                what = signal.Signals(signum).name
                print(f"[swarm] {name} ignored {what} for {grace:g} s: killing it", flush=True)
                proc.kill()
                proc.wait()

    def kill_all(self) -> None:
        """SIGKILL every process still running (safe in a signal handler)."""
        for proc in list(self.procs.values()):
            if proc.returncode is None:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(proc.pid, signal.SIGKILL)

    def exit_codes(self) -> dict[str, int | None]:
        """Exit code of every process (None while running)."""
        return {name: proc.poll() for name, proc in self.procs.items()}
