"""Run a whole swarm with one command: arena, N controllers, recorder; then a summary.

``python -m launch_scripts.swarm --robots 16 --method modular --duration 180 --out runs/demo``

Starts the recorder, the controllers (one process per robot by default;
``--hosted`` puts every robot node in one process, ``--per-process K`` K per
process) and the arena, each as ``ros2 run`` would (the executables found
through the ament index); waits until the arena has simulated ``--duration``
seconds; stops the others with SIGINT (SIGKILL after a grace period, as a
hung rclpy process may ignore signals) and prints the bag's summary.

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
import shutil
import sys
import time
from pathlib import Path

from sim_world.config import load_world_config
from sim_world.configio import ConfigError
from sim_world.placement import PlacementError, check_fits
from swarm_rl.ros import processes

GRACE = 10.0  # wall seconds a node gets to stop after SIGINT


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m launch_scripts.swarm", description=__doc__.split("\n\n")[0]
    )
    p.add_argument("--robots", type=int, default=16, help="robots (default 16)")
    p.add_argument("--method", default="modular", help="collision-avoidance method")
    p.add_argument("--reward", help="reward (delta, omega, ei; default: robot.yaml)")
    p.add_argument("--arena", default="arena1", help="arena name in world.yaml")
    p.add_argument("--seed", type=int, default=0, help="root seed (default 0)")
    p.add_argument("--duration", type=float, default=180.0, help="simulated seconds (180)")
    p.add_argument("--out", type=Path, required=True, help="run directory (must be new or empty)")
    p.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep")
    p.add_argument("--learning", choices=("on", "off"), default="on")
    hosting = p.add_mutually_exclusive_group()
    hosting.add_argument("--hosted", action="store_true", help="all robots in one process")
    hosting.add_argument("--per-process", type=int, default=1, help="robots per process (1)")
    p.add_argument("--policy-in", help="learner state per robot to load, {robot} = id")
    p.add_argument("--policy-out", help="learner state per robot to save, {robot} = id")
    p.add_argument("--no-record", action="store_true", help="run without the recorder")
    p.add_argument("--startup-timeout", type=float, default=120.0, help="wall s (120)")
    p.add_argument("--allow-network", action="store_true", help="run DDS un-isolated")
    p.add_argument("--quiet", action="store_true", help="do not echo the arena's log")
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
        check_fits(world, options.robots)
    except PlacementError as error:
        parser.error(f"--robots {options.robots}: {error}")
    if options.out.exists() and any(options.out.iterdir()):
        parser.error(f"--out {options.out}: exists and is not empty; choose a new directory")


def groups(robots: int, per_process: int) -> list[list[int]]:
    """Robot ids split into processes of `per_process` each (the last may be smaller)."""
    ids = list(range(robots))
    return [ids[i : i + per_process] for i in range(0, robots, per_process)]


def commands(options: argparse.Namespace) -> dict[str, list[str]]:
    """The command line of every process of the run, by process name."""
    py = sys.executable
    common = ["--seed", str(options.seed), "--arena", options.arena]
    out: dict[str, list[str]] = {}
    if not options.no_record:
        rec = [py, processes.executable("swarm_rl", "recorder")]
        out["recorder"] = [
            *rec,
            "--out",
            str(options.out / "bag"),
            "--robots",
            str(options.robots),
        ]
    per = options.robots if options.hosted else options.per_process
    ctl = [py, processes.executable("swarm_rl", "controller"), *common]
    ctl += ["--method", options.method, "--learning", options.learning]
    for flag, value in (
        ("--reward", options.reward),
        ("--policy-in", options.policy_in),
        ("--policy-out", options.policy_out),
    ):
        if value:
            ctl += [flag, value]
    for ids in groups(options.robots, per):
        name = f"controller_{ids[0]}" if len(ids) == 1 else f"controller_{ids[0]}-{ids[-1]}"
        spec = str(ids[0]) if len(ids) == 1 else f"{ids[0]}-{ids[-1]}"
        out[name] = [*ctl, "--robots", spec]
    out["arena"] = [
        py, processes.executable("sim_world", "arena"), *common,
        "--robots", str(options.robots), "--duration", str(options.duration),
        "--mode", options.mode, "--summary", str(options.out / "arena_summary.json"),
        "--ros-args", "-p", f"arena.recorders:={0 if options.no_record else 1}",
        "-p", f"arena.startup_timeout:={float(options.startup_timeout)}",
    ]  # fmt: skip
    return out


def run(options: argparse.Namespace) -> int:
    """Start every process, wait for the arena, stop the rest; the arena's exit code."""
    options.out.mkdir(parents=True, exist_ok=True)
    logs = options.out / "logs"
    logs.mkdir(exist_ok=True)
    group = processes.Group(logs, processes.child_environment())
    started = time.monotonic()
    try:
        for name, argv in commands(options).items():
            group.start(name, argv, echo=name == "arena" and not options.quiet)
        code = group.wait("arena")
    except KeyboardInterrupt:
        print("[swarm] interrupted: stopping every process", flush=True)
        code = 130
    finally:
        group.stop_all(GRACE)
    print(f"[swarm] all processes stopped after {time.monotonic() - started:.1f} s wall time")
    for name, rc in group.exit_codes().items():
        if rc not in (0, None):
            print(f"[swarm] {name} exited with {rc} (log: {logs / (name + '.log')})")
    return code


def report(options: argparse.Namespace) -> None:
    """Print the bag's summary and write it to summary.json."""
    from swarm_rl.bag.reader import read_run
    from swarm_rl.bag.summary import format_summary, summary

    figures = summary(read_run(options.out, robots=options.robots))
    (options.out / "summary.json").write_text(json.dumps(figures, indent=1, default=str) + "\n")
    print(format_summary(figures))


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the process exit code."""
    parser = _parser()
    options = parser.parse_args(argv)
    _check(parser, options)
    if not processes.network_isolated() and not options.allow_network:
        if shutil.which("unshare") is None:
            parser.error("not in an isolated network namespace and no `unshare`; "
                         "run inside one or pass --allow-network")  # fmt: skip
        return processes.rerun_isolated(sys.argv if argv is None else [sys.argv[0], *argv])
    code = run(options)
    if code == 0 and not options.no_record:
        report(options)
    return code


if __name__ == "__main__":
    sys.exit(main())
