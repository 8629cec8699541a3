"""Run a whole swarm with one command: arena, N controllers, recorder; then a summary.

``python -m launch_scripts.swarm --robots 16 --method modular --duration 180 --out runs/demo``

Every robot and world setting is also a flag of its dotted name, generated
from the configuration tree as the experiment CLI's are (``--robot.ucb.exploration
0.5``, ``--world.pucks.count 40``; ``--help`` lists them); the nodes get them as
their ROS parameters (``-p robot.ucb.exploration:=0.5``). ``--method``,
``--reward`` and ``--arithmetic`` are shortcuts for ``--robot.method.name``,
``--robot.reward.kind`` and ``--robot.ucb.arithmetic``.

Starts the recorder, the controllers (one process per robot by default;
``--hosted`` puts every robot node in one process, ``--per-process K`` K per
process) and the arena, each as ``ros2 run`` would (the executables found
through the ament index); waits until the arena has simulated ``--duration``
seconds; stops the others with SIGINT (SIGKILL after a grace period, as a
hung rclpy process may ignore signals), the recorder last, and prints the
bag's summary.

SIGINT, SIGTERM or SIGHUP to the launcher stop the run the same way (and it
still writes the summary); a second one kills every process. The processes
it started stop by themselves when it dies (`swarm_contracts.ros.lifeline`).

Written to ``--out``: ``bag/`` (rosbag2, MCAP), ``arena_summary.json`` (the
arena's counters), ``summary.json`` (the bag's summary) and ``logs/`` (one
log per process).

Network isolation: DDS must not reach the machine's network here. Outside a
network namespace holding only loopback, the launcher re-runs itself inside
a new one (``unshare --net``, with ``--user --map-root-user`` when not root);
if that is impossible it refuses, unless ``--allow-network`` is given (then
set ROS_DOMAIN_ID to keep parallel runs apart).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import sys
import threading
import time
from pathlib import Path
from types import FrameType

from sim_world.config import (
    add_world_arguments,
    load_world_config,
    with_world_overrides,
    world_overrides,
)
from sim_world.placement import PlacementError, check_fits
from swarm_contracts.configio import ConfigError, parameter_arguments, with_overrides
from swarm_contracts.ros import lifeline
from swarm_rl.config import SHORTCUTS, add_robot_arguments, load_robot_config, robot_overrides
from swarm_rl.ros import launch_options, processes

GRACE = 10.0  # wall seconds a node gets to stop after SIGINT
RECORDER_LOST_STATUS = 3  # the arena's exit status when the recorder died (sim_world.ros.arena)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m launch_scripts.swarm", description=__doc__.split("\n\n")[0]
    )
    launch_options.add_to(p)  # the launch file's arguments are made from the same list
    # every robot and world setting as a flag, generated from the configuration tree
    # (as the experiment CLI's); they reach the nodes as their ROS parameters
    add_robot_arguments(p)
    add_world_arguments(p)
    return p


def _check(parser: argparse.ArgumentParser, options: argparse.Namespace) -> None:
    if options.robots < 1:
        parser.error(f"--robots {options.robots}: need at least 1")
    if options.duration <= 0:
        parser.error(f"--duration {options.duration}: must be positive (simulated seconds)")
    if options.per_process < 1:
        parser.error(f"--per-process {options.per_process}: need at least 1")
    try:  # before thousands of processes are started for a swarm that cannot exist
        world = load_world_config(None, options.arena)
    except ConfigError as error:
        parser.error(f"--arena {options.arena}: {error}")
    try:
        world = with_world_overrides(world, world_overrides(options))
        with_overrides(load_robot_config(), robot_overrides(options), "command line", "robot.")
    except ConfigError as error:
        parser.error(str(error))
    try:
        check_fits(world, options.robots)
    except PlacementError as error:
        parser.error(f"--robots {options.robots}: {error}")
    if options.startup_timeout <= 0:
        parser.error(f"--startup-timeout {options.startup_timeout}: must be positive (seconds)")
    if options.out.exists() and any(options.out.iterdir()):
        parser.error(f"--out {options.out}: exists and is not empty; choose a new directory")
    try:
        options.out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        parser.error(f"--out {options.out}: cannot create it: {error.strerror}")


def commands(options: argparse.Namespace) -> dict[str, list[str]]:
    """The command line of every process of the run, by process name."""
    py = sys.executable
    common = ["--seed", str(options.seed)]
    out: dict[str, list[str]] = {}
    if not options.no_record:
        rec = [py, processes.executable("swarm_rl", "recorder")]
        out["recorder"] = [
            *rec,
            "--out",
            str(options.out / "bag"),
            "--robots",
            str(options.robots),
            "--log-time",
            options.bag_time,
        ]
    per = options.robots if options.hosted else options.per_process
    robot = robot_overrides(options)
    # the shortcuts' settings travel as the shortcut flags, the others as ROS parameters
    values = {flag: robot.pop(key, None) for flag, key in SHORTCUTS.items()}
    values.update(
        learning=options.learning, policy_in=options.policy_in, policy_out=options.policy_out
    )
    ctl = [py, processes.executable("swarm_rl", "controller"), *common]
    ctl += launch_options.controller_flags(values)
    for ids in launch_options.groups(options.robots, per):
        name = f"controller_{ids[0]}" if len(ids) == 1 else f"controller_{ids[0]}-{ids[-1]}"
        spec = str(ids[0]) if len(ids) == 1 else f"{ids[0]}-{ids[-1]}"
        out[name] = [*ctl, "--robots", spec]
        if robot:
            out[name] += ["--ros-args", *parameter_arguments(robot, "robot.")]
    out["arena"] = [
        py, processes.executable("sim_world", "arena"), *common, "--arena", options.arena,
        "--robots", str(options.robots), "--duration", str(options.duration),
        "--mode", options.mode, "--summary", str(options.out / "arena_summary.json"),
        "--ros-args", "-p", f"arena.recorders:={0 if options.no_record else 1}",
        "-p", f"arena.startup_timeout:={float(options.startup_timeout)}",
        "-p", f"arena.standard_topics:={str(not options.no_standard).lower()}",
        *parameter_arguments(world_overrides(options), "world."),
    ]  # fmt: skip
    return out


PARENT_DIED = signal.SIGUSR1
"""What the launcher re-run in a namespace gets when its first run dies (`lifeline`).

Not SIGTERM: the kernel sends it once per thread of the dead parent, and a
repeated stop signal would kill the run instead of stopping it.
"""


class Signals:
    """SIGINT, SIGTERM, SIGHUP: the first stops the run cleanly, a second kills every process.

    `PARENT_DIED` stops the run as the first signal does, and never escalates.
    """

    def __init__(self, group: processes.Group) -> None:
        self.group = group
        self.received: list[int] = []
        self.stop = threading.Event()
        """Set by the first signal, when the arena exits, or when another process refuses."""
        self.refused = ""
        """The process that exited with status 2 (bad input), if any but the arena did."""

    def install(self) -> Signals:
        """Handle the stop signals (before any process is started)."""
        for signum in (*processes.STOP_SIGNALS, PARENT_DIED):
            signal.signal(signum, self.handler)
        return self

    def handler(self, signum: int, _frame: FrameType | None) -> None:
        """Stop, or escalate; os.write because print is not safe in a signal handler."""
        if signum == PARENT_DIED and PARENT_DIED in self.received:
            return
        self.received.append(signum)
        name = signal.Signals(signum).name
        if signum == PARENT_DIED:
            name = "the launcher that started this one died"
        if len(self.received) == 1:
            os.write(1, f"[swarm] {name}: stopping every process (again: kill)\n".encode())
            self.stop.set()
        else:
            os.write(1, f"[swarm] {name} again: killing every process\n".encode())
            self.group.kill_all()

    def watch(self, name: str) -> None:
        """Set `stop` when the arena exits, or `name` refuses its input (status 2)."""
        proc = self.group.procs[name]

        def wait() -> None:
            # Any other exit is a fault the run survives (a robot goes absent).
            if proc.wait() == 2 and name != "arena":
                self.refused = self.refused or name
            if name == "arena" or self.refused:
                self.stop.set()

        threading.Thread(target=wait, daemon=True).start()


def _last_lines(log: Path, n: int = 1) -> list[str]:
    lines = [line for line in log.read_text(errors="replace").splitlines() if line.strip()]
    return lines[-n:] if lines else ["(empty log)"]


def _last_line(log: Path) -> str:
    return _last_lines(log)[0]


def _show_arena_errors(log: Path) -> None:
    """Print the errors and warnings among the arena log's last 20 lines (else its last 3)."""
    tail = _last_lines(log, 20)
    errors = [line for line in tail if " ERROR: " in line or " WARNING: " in line]
    for line in errors[-5:] or tail[-3:]:
        print(f"[swarm] arena.log: {line}")


def run(options: argparse.Namespace) -> int:
    """Start every process, wait for the arena (or a signal), stop the rest; the exit code.

    That is the arena's exit code, 128 + the signal's number after a signal,
    or 2 when a process refused its input (exited with status 2).
    """
    options.out.mkdir(parents=True, exist_ok=True)
    logs = options.out / "logs"
    logs.mkdir(exist_ok=True)
    group = processes.Group(logs, processes.child_environment())
    signals = Signals(group).install()
    started = time.monotonic()
    try:
        for name, argv in commands(options).items():
            if signals.stop.is_set():
                break
            group.start(name, argv, echo=name == "arena" and not options.quiet)
            signals.watch(name)
        signals.stop.wait()
    finally:
        # A process that refused its input stops a run that never started, often
        # while the others are still importing: SIGTERM, which ends a Python
        # process without a KeyboardInterrupt traceback before its handlers are
        # installed and stops it cleanly (like SIGINT) after.
        group.stop_all(GRACE, signum=signal.SIGTERM if signals.refused else signal.SIGINT)
    print(f"[swarm] all processes stopped after {time.monotonic() - started:.1f} s wall time")
    for name, rc in group.exit_codes().items():
        if rc not in (0, None):
            print(f"[swarm] {name} exited with {rc} (log: {logs / (name + '.log')})")
    if signals.received:
        return 128 + signals.received[0]
    if signals.refused:
        print(f"[swarm] {signals.refused}: {_last_line(logs / (signals.refused + '.log'))}")
        return 2
    code = group.exit_codes()["arena"]
    if code not in (0, None, RECORDER_LOST_STATUS) and options.quiet:
        _show_arena_errors(logs / "arena.log")  # what went wrong, without opening the log
    if code == RECORDER_LOST_STATUS and not options.no_record:
        for line in [line for line in group.tail("recorder") if " ERROR: " in line][-1:]:
            print(f"[swarm] recorder: {line}", flush=True)  # its cause, e.g. a full disk
        print(f"[swarm] the recorder died during the run (exit {group.exit_codes()['recorder']}); "
              f"the arena stopped the run (status {code}); read what it wrote with: python -m "
              f"swarm_harness.bag recover {options.out / 'bag'} --out {options.out / 'recovered'}",
              flush=True)  # fmt: skip
    return code


def report(options: argparse.Namespace) -> None:
    """Print the bag's summary and write it to summary.json."""
    from swarm_harness.bag.reader import read_run
    from swarm_harness.bag.summary import format_summary, summary

    figures = summary(read_run(options.out, robots=options.robots))
    (options.out / "summary.json").write_text(json.dumps(figures, indent=1, default=str) + "\n")
    print(format_summary(figures))


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the process exit code."""
    lifeline.follow_parent(PARENT_DIED)  # the re-run in a namespace follows its first run
    parser = _parser()
    options = parser.parse_args(argv)
    _check(parser, options)
    if not processes.network_isolated() and not options.allow_network:
        if shutil.which("unshare") is None:
            parser.error("not in an isolated network namespace and no `unshare`; "
                         "run inside one or pass --allow-network")  # fmt: skip
        return processes.rerun_isolated(sys.argv if argv is None else [sys.argv[0], *argv])
    code = run(options)
    stopped = code > 128  # by a signal: the bag was closed, summarise what there is
    if (code == 0 or stopped) and not options.no_record:
        try:
            report(options)
        except Exception as error:  # one line, whatever the bag reader raised
            print(f"[swarm] no summary of {options.out / 'bag'}: {error}", file=sys.stderr)
    return code


if __name__ == "__main__":
    sys.exit(main())
