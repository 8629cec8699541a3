"""What the standard topics cost: the same run with and without them, side by side.

``python bench/bench_standard.py [--robots 4 16 36] [--duration 60] [--repeat 2] [--record]``

For each N it launches the swarm (hosted: all robots in one process, the
layout where the arena's own work matters most) with the standard topics on
(scan, odom, /tf, /diagnostics; the default) and off (``--no-standard``),
alternating, and prints the arena's ticks per wall second of each (best of
``--repeat``) and the ratio. With ``--record`` the recorder runs too, so
every standard message is also built, sent and written into the bag (without
it, nobody subscribes and the arena builds none of them). First, the
arena's own cost: the CPU time of `StandardTopics.publish` per tick with
every standard topic subscribed (by raw readers in the same process), N
robots. Re-runs itself in a private network namespace when not in one.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from machine_info import describe  # noqa: E402

from swarm_rl.ros import processes  # noqa: E402


def run(robots: int, duration: float, standard: bool, record: bool, out: Path) -> float:
    """One launched run; the arena's ticks per wall second."""
    argv = [sys.executable, "-m", "launch_scripts.swarm", "--robots", str(robots), "--hosted",
            "--duration", str(duration), "--out", str(out), "--quiet", "--seed", "1"]  # fmt: skip
    argv += [] if standard else ["--no-standard"]
    argv += [] if record else ["--no-record"]
    done = subprocess.run(argv, cwd=ROOT, env=processes.child_environment(),
                          capture_output=True, text=True, check=False)  # fmt: skip
    if done.returncode != 0:
        raise RuntimeError(done.stdout[-2000:] + done.stderr[-2000:])
    summary = json.loads((out / "arena_summary.json").read_text())
    return summary["ticks"] / summary["wall_seconds"]


def arena_cost(robots: int, ticks: int = 300) -> float:
    """CPU us per tick of `StandardTopics.publish` for `robots` robots, everything subscribed."""
    import rclpy
    from nav_msgs.msg import Odometry
    from rclpy.node import Node
    from sensor_msgs.msg import LaserScan
    from tf2_msgs.msg import TFMessage

    from sim_world import World, load_world_config
    from sim_world.ros.standard import StandardTopics
    from swarm_contracts.ros import topics
    from swarm_contracts.types import Command

    rclpy.init()
    try:
        config = load_world_config(None, "arena1")
        world = World(config, robots)
        observation, _ = world.reset(seed=1)
        arena, reader = Node("bench_arena"), Node("bench_reader")
        standard = StandardTopics(arena, config, robots)
        for i in range(robots):
            for kind, name in ((LaserScan, topics.SCAN), (Odometry, topics.ODOM)):
                reader.create_subscription(kind, topics.robot_topic(i, name), len,
                                           topics.STANDARD, raw=True)  # fmt: skip
        reader.create_subscription(TFMessage, topics.TF, len, topics.STANDARD, raw=True)
        pubs = [*standard.scan_pubs, *standard.odom_pubs, standard.tf_pub]
        deadline = time.monotonic() + 20
        while not all(pub.get_subscription_count() for pub in pubs):
            if time.monotonic() > deadline:
                raise RuntimeError("the readers did not match")
            time.sleep(0.05)  # discovery, in another thread of this process
        zero = Command(*(np.zeros(robots) for _ in range(2)), np.zeros(robots, dtype=np.uint8))
        cpu = 0.0
        for _ in range(ticks):
            start = time.process_time()
            standard.publish(observation)
            cpu += time.process_time() - start
            observation, _ = world.step(zero)
        arena.destroy_node()
        reader.destroy_node()
        return cpu / ticks * 1e6
    finally:
        rclpy.shutdown()


def main() -> None:
    """Run every N both ways and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robots", type=int, nargs="+", default=[4, 16, 36])
    parser.add_argument("--duration", type=float, default=60.0, help="simulated s per run")
    parser.add_argument("--repeat", type=int, default=2, help="runs of each, alternating")
    parser.add_argument("--record", action="store_true", help="with the recorder")
    options = parser.parse_args()
    if not processes.network_isolated():
        inner = " ".join([sys.executable, *sys.argv])
        isolated = ["unshare", "--net", "bash", "-c", f"ip link set lo up && exec {inner}"]
        raise SystemExit(subprocess.call(isolated))
    print(describe())
    print("$", " ".join(["python", *sys.argv]))
    for robots in options.robots:
        cost = arena_cost(robots)
        print(
            f"N={robots:3d}: the arena's StandardTopics.publish {cost:6.0f} us CPU per tick "
            f"({cost / robots:5.1f} us per robot), everything subscribed",
            flush=True,
        )
    with tempfile.TemporaryDirectory() as tmp:
        for robots in options.robots:
            rates: dict[bool, list[float]] = {True: [], False: []}
            for repeat in range(options.repeat):
                for standard in (True, False):
                    out = Path(tmp) / f"{robots}_{standard}_{repeat}"
                    rates[standard].append(run(robots, options.duration, standard,
                                               options.record, out))  # fmt: skip
            on, off = max(rates[True]), max(rates[False])
            print(f"N={robots:3d} hosted{' +recorder' if options.record else ''}: standard on "
                  f"{on:7.1f} ticks/s, off {off:7.1f} ticks/s, on/off {on / off:5.0%} "
                  f"(all runs: on {[round(r) for r in rates[True]]}, "
                  f"off {[round(r) for r in rates[False]]})", flush=True)  # fmt: skip
    print("load after:", Path("/proc/loadavg").read_text().strip())


if __name__ == "__main__":
    main()
