"""Benchmark of the ROS swarm: simulated seconds per wall second, against a bare rclpy echo.

``python bench/bench_ros.py [--robots 4 16 36] [--duration 60] [--json out.json]``

For each N and layout (one process per robot, all robots hosted in one
process) it runs the real swarm (arena + controllers, lockstep, no recorder)
and the bare echo of the same topics, messages and QoS (bench/ros_echo.py),
one after the other in the same invocation (``--repeat R`` alternates R runs
of each and keeps the best of each, the machine being shared), and prints ticks per second,
simulated seconds per wall second, the swarm's share of the echo's rate, and
the peak memory (VmHWM) per controller process. It also runs the echo with
its robots keeping sim time (``ros_echo.py robots --clock``: each takes
/clock every tick, as every controller must with ``use_sim_time``) and
prints that echo's share of the bare one: the most any controller with a
sim-time clock can reach, whatever it computes. Last, the CPU time of the
robot core's `act` per robot and tick as the controllers log it at exit,
next to the same `act` (batches of one, N brains) timed alone in one warm
process. Start-up (process launch and
discovery) is excluded from the rates. It re-runs itself in a private network
namespace when not in one.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from machine_info import describe, machine  # noqa: E402

from launch_scripts import swarm  # noqa: E402
from sim_world.config import load_world_config  # noqa: E402
from swarm_rl.ros import processes  # noqa: E402

DT = load_world_config().dt
"""The world's tick, s (world.yaml's, as the arena runs it)."""


def peak_rss_mb(pid: int) -> float:
    """Peak resident memory of process `pid`, MB (VmHWM)."""
    status = Path(f"/proc/{pid}/status").read_text()
    return int(re.search(r"VmHWM:\s*(\d+) kB", status).group(1)) / 1024


def run_swarm(
    robots: int, hosted: bool, duration: float, work: Path, standard: bool = True
) -> dict:
    """One lockstep run of the real swarm; its rate and the controllers' peak memory.

    `standard` False: the arena does not publish the standard topics (scan,
    odom, /tf, /diagnostics; the launcher's --no-standard), which the echo
    does not publish either.
    """
    out = work / f"swarm_{robots}_{'hosted' if hosted else 'procs'}"
    argv = ["--robots", str(robots), "--duration", str(duration), "--out", str(out)]
    argv += ["--no-record", "--seed", "1"] + (["--hosted"] if hosted else [])
    argv += [] if standard else ["--no-standard"]
    options = swarm._parser().parse_args(argv)
    out.mkdir(parents=True)
    group = processes.Group(out, processes.child_environment())
    commands = swarm.commands(options)
    for name, command in commands.items():
        group.start(name, command)
    memory: list[float] = []
    while group.procs["arena"].poll() is None:
        # the arena exits at the end of the duration; controllers live on until stopped
        memory = [peak_rss_mb(p.pid) for n, p in group.procs.items() if n.startswith("controller")]
        time.sleep(0.2)
    group.stop_all(10.0)
    summary = json.loads((out / "arena_summary.json").read_text())
    rate = summary["ticks"] / summary["wall_seconds"]
    thinking = _thinking(out)
    return {"ticks_per_s": rate, "memory_mb": memory, "faults": summary["faults"], **thinking}


def _thinking(logs: Path) -> dict:
    """Each controller's `act` CPU time per tick, from the line it logs at exit (mean, us)."""
    pattern = re.compile(r"thinking took ([\d.]+) us CPU per tick over (\d+) ticks")
    found = [pattern.search(p.read_text()) for p in logs.glob("controller_*.log")]
    means = [float(m.group(1)) for m in found if m]
    return {"act_us_per_tick": sum(means) / len(means) if means else float("nan")}


def core_alone(robots: int, ticks: int = 600) -> float:
    """`act` of a batch of one, us CPU per tick, with `robots` such brains in one warm process.

    The same robot core and observations as in the swarm's controllers (a
    world of `robots` robots, one brain per robot), timed over a replay of
    recorded observations, without ROS: the figure to hold the controllers'
    logged `act` time against.
    """
    from launch_scripts.inprocess import as_messages
    from sim_world import World
    from swarm_contracts.types import Command
    from swarm_rl.config import load_robot_config
    from swarm_rl.robot import ArenaGeometry, RobotBatch

    world_config = load_world_config(arena="arena1")
    geometry = ArenaGeometry.from_arena(world_config.arena)
    config = load_robot_config()  # the controllers' (the swarm runs modular, learning)

    def brains() -> list:
        return [RobotBatch(config, geometry, [1], [i], dt=world_config.dt) for i in range(robots)]

    world, live = World(world_config, robots), brains()
    obs, _ = world.reset(seed=1)
    recorded = []
    for _ in range(ticks):
        rounded = as_messages(obs)  # what the controllers read from their messages
        rows = [rounded.select(slice(i, i + 1)) for i in range(robots)]
        recorded.append(rows)
        obs, _ = world.step(
            Command.concatenate([b.act(r) for b, r in zip(live, rows, strict=True)])
        )
    fresh = brains()
    start = time.process_time()
    for rows in recorded:
        for brain, r in zip(fresh, rows, strict=True):
            brain.act(r)
    return (time.process_time() - start) / (ticks * robots) * 1e6


def run_echo(robots: int, hosted: bool, ticks: int, work: Path, clock: bool = False) -> dict:
    """The bare echo with the same layout (`clock`: its robots keep sim time); its rate."""
    out = work / f"echo_{robots}_{'hosted' if hosted else 'procs'}{'_clock' if clock else ''}"
    out.mkdir(parents=True)
    group = processes.Group(out, processes.child_environment())
    echo = [sys.executable, str(ROOT / "bench" / "ros_echo.py")]
    groups = [list(range(robots))] if hosted else [[i] for i in range(robots)]
    for ids in groups:
        argv = [*echo, "robots", "--ids", f"{ids[0]}-{ids[-1]}"] + (["--clock"] if clock else [])
        group.start(f"robots_{ids[0]}", argv)
    group.start("world", [*echo, "world", "--robots", str(robots), "--ticks", str(ticks)])
    code = group.wait("world", timeout=600)
    group.stop_all(10.0)
    lines = [ln for ln in (out / "world.log").read_text().splitlines() if ln.startswith("{")]
    if code != 0 or not lines:
        raise RuntimeError(f"echo failed: {(out / 'world.log').read_text()}")
    return json.loads(lines[-1])


def main() -> None:
    """Run every configuration and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robots", type=int, nargs="+", default=[4, 16, 36])
    parser.add_argument("--duration", type=float, default=60.0, help="simulated s per swarm run")
    parser.add_argument("--layouts", nargs="+", default=["procs", "hosted"])
    parser.add_argument(
        "--repeat", type=int, default=1, help="runs of each, alternating; best kept"
    )
    parser.add_argument("--json", type=Path, help="also write the figures here")
    parser.add_argument("--no-standard", action="store_true",
                        help="the arena without scan, odom, /tf, /diagnostics")  # fmt: skip
    options = parser.parse_args()
    if not processes.network_isolated():
        inner = [sys.executable, *sys.argv]
        raise SystemExit(
            subprocess.call(
                ["unshare", "--net", "bash", "-c", "ip link set lo up && exec " + " ".join(inner)]
            )
        )
    print(describe())
    print("arena standard topics:", "off (--no-standard)" if options.no_standard else "on")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for robots in options.robots:
            alone = core_alone(robots)
            for layout in options.layouts:
                hosted = layout == "hosted"
                reals, echoes, clocked = [], [], []
                ticks = round(options.duration / DT)
                for repeat in range(options.repeat):  # alternate, so all see the same load
                    work = Path(tmp) / str(repeat)
                    reals.append(run_swarm(robots, hosted, options.duration, work,
                                           standard=not options.no_standard))  # fmt: skip
                    echoes.append(run_echo(robots, hosted, ticks, work))
                    clocked.append(run_echo(robots, hosted, ticks, work, clock=True))
                real = max(reals, key=lambda r: r["ticks_per_s"])
                row = {
                    "robots": robots,
                    "layout": layout,
                    **real,
                    "echo_ticks_per_s": max(e["ticks_per_s"] for e in echoes),
                    "echo_clock_ticks_per_s": max(e["ticks_per_s"] for e in clocked),
                    "act_alone_us": alone,
                }
                rows.append(row)
                _print_row(row)
    print("load after:", Path("/proc/loadavg").read_text().strip())
    if options.json:
        options.json.write_text(json.dumps({"machine": machine(), "rows": rows}, indent=1))


def _print_row(row: dict) -> None:
    rate, echo = row["ticks_per_s"], row["echo_ticks_per_s"]
    clocked = row["echo_clock_ticks_per_s"]
    # the controllers log act per tick of their brain: one robot, or all N hosted
    act = row["act_us_per_tick"] / (row["robots"] if row["layout"] == "hosted" else 1)
    memory = row["memory_mb"]
    per = sum(memory) / len(memory) if memory else float("nan")
    print(
        f"N={row['robots']:3d} {row['layout']:6s} swarm {rate:7.1f} ticks/s = {rate * DT:6.1f}x "
        f"real time | echo {echo:7.1f} ticks/s | swarm/echo {rate / echo:5.0%} | "
        f"echo with /clock {clocked:7.1f} ticks/s = {clocked / echo:5.0%} of echo | "
        f"act {act:5.1f} us per robot-tick in the controllers, "
        f"{row['act_alone_us']:4.1f} us alone | "
        f"controller memory {per:6.1f} MB/process ({len(memory)} processes) | "
        f"faults {row['faults'] or 'none'}",
        flush=True,
    )


if __name__ == "__main__":
    main()
