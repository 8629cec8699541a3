"""Golden digests of whole runs: a sha256 over everything a run produces, per case.

A case is world + robots in one process (an arena, a method, a number of
worlds batched, a seed) run for --ticks ticks. Every tick hashes the
observation (all fields), the command, the events (arrays and records) and
the decision records; the end hashes the learner tables, the stage
counters and the world's state (poses, pucks, deliveries). A world-only
case (random-walk commands, no robots) covers the world for 100 robots.

Used to check that a speed-up changes no result by a single bit: run it
before and after and compare the printed digests (or --check a file saved
from an earlier run).

    python bench/digest.py [--ticks 2000] [--save FILE | --check FILE] [--quick]

bench/digest_golden.txt holds the digests at the issue-11 defaults for --ticks
2000; its *-previous-* cases run the defaults before issue 11. Every case
was regenerated when the simulation's exp, log, sin, cos and atan2 moved
from numpy and the C library to swarm_contracts.fmath (issue 15): since then no
digest depends on the CPU. Checked identical on an Intel Xeon with AVX-512
under NPY_DISABLE_CPU_FEATURES unset, "X86_V4" and "X86_V3 X86_V4", and
with NUMBA_CPU_NAME=generic (test/foundation/test_cpu_independence.py runs all four in
CI), and on an AMD EPYC with AVX2 and no AVX-512 (2026-12-16: all 21
digests match the golden file made on the Xeon), and on an AMD EPYC of
family 25 model 17 (Zen 4) with AVX-512 (2026-12-21: all 23 match, with the
robot core compiled, under NUMBA_CPU_NAME=generic too, and the full suite's
test_cpu_independence passed there). Before that change the robot cases
differed between AVX-512 and AVX2 code paths.
"""

from __future__ import annotations

import argparse
import hashlib
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # this checkout first

from machine_info import describe

from sim_world import Command, WorldBatch, load_world_config
from swarm_contracts.configio import with_overrides
from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch

# (name, arena, robot-config overrides, robots, worlds, first seed)
CASES = [
    ("modular-a1-single", "arena1", {}, 36, 1, 0),
    ("modular-a1-batch3", "arena1", {}, 36, 3, 0),
    ("modular-ext-a3-batch2", "arena3", {"method.state": "extended"}, 24, 2, 7),
    (
        "modular-step-vote-a2",
        "arena2",
        {"council.sigma_unit": "step", "council.credit": "vote"},
        36,
        1,
        3,
    ),
    ("modular-ei-a1-batch2", "arena1", {"reward.kind": "ei"}, 16, 2, 11),
    ("r_learning-a2-batch2", "arena2", {"method.name": "r_learning"}, 36, 2, 5),
    (
        "q_learning_ct-a3",
        "arena3",
        {"method.name": "q_learning_ct", "reward.kind": "omega"},
        36,
        1,
        2,
    ),
    ("r_alg-a1-batch2", "arena1", {"method.name": "r_learning_algorithmic"}, 30, 2, 9),
    ("dynamic_window-a1", "arena1", {"method.name": "dynamic_window"}, 36, 1, 4),
    ("random-a3", "arena3", {"method.name": "random"}, 8, 1, 6),
]

# The readings (docs/model.md, "World readings" and "The readings that decide
# the claims"): each case names every setting that differs from the defaults.
# `previous` is the whole reading set of the defaults before issue 11; its
# cases must reproduce the digests the defaults gave before (the first world-only
# and robot cases of commit b519376: 8b7674cc... and 0c044f39...).
PREVIOUS_WORLD = {
    "sensor.model": "sector",
    "physics.push": False,
    "robot.max_turn_rate_deg": 180.0,
}
PREVIOUS_ROBOT = {
    "avoidance.end": "time",
    "avoidance.collision_ends": "clear",
    "foraging.heading_gain": 4.0,
    "foraging.max_angular_speed": 3.0,
    "council.credit": "executed",
    "ucb.bonus_scale": "range",
}
ARGOS_SIMULATOR = {"body_scale": 2.6165}
FIXED_OTHER_READINGS = {
    "ucb.arithmetic": "fixed",
    "council.sigma_unit": "step",
    "council.clear_vote": "heading",
    "ucb.bonus_scale": "range",
}  # argos sensor and pushing are defaults
# (name, world-setting overrides, robots, worlds, first seed): world only
READING_CASES = [
    ("world-only-previous-4x36", PREVIOUS_WORLD, 36, 4, 1),
    ("world-only-sector-4x36", {"sensor.model": "sector"}, 36, 4, 1),
    ("world-only-nopush-4x36", {"physics.push": False}, 36, 4, 1),
    ("world-only-scale2.6165-4x30", {"body_scale": 2.6165}, 30, 4, 1),
    ("world-only-argos-simulator-2x36", ARGOS_SIMULATOR, 36, 2, 1),
]
# (name, arena, robot overrides, world overrides, robots, worlds, first seed)
ROBOT_READING_CASES = [
    ("modular-previous-a1-single", "arena1", PREVIOUS_ROBOT, PREVIOUS_WORLD, 36, 1, 0),
    ("modular-heading-a1-batch2", "arena1", {"council.clear_vote": "heading"}, {}, 36, 2, 0),
    ("modular-argos-simulator-a1-batch2", "arena1", {}, ARGOS_SIMULATOR, 36, 2, 0),
    # ucb.arithmetic: fixed (issue 16): the integer learner and council
    ("modular-fixed-a1-batch2", "arena1", {"ucb.arithmetic": "fixed"}, {}, 36, 2, 0),
    ("modular-fixed-step-heading-range-a2", "arena2", FIXED_OTHER_READINGS, {}, 36, 1, 3),
]


def _feed(h: hashlib._Hash, *values: object) -> None:
    for value in values:
        if value is None:
            h.update(b"None")
        elif isinstance(value, np.ndarray):
            h.update(str((value.dtype.str, value.shape)).encode())
            h.update(np.ascontiguousarray(value).tobytes())
        else:
            h.update(repr(value).encode())


def _observation(h: hashlib._Hash, obs: object) -> None:
    _feed(h, obs.tick, obs.time, obs.ranges, obs.kinds, obs.neighbour_heading)
    _feed(h, obs.neighbour_state, obs.pose, obs.carrying)


def _events(h: hashlib._Hash, events: object) -> None:
    _feed(h, events.picked_up, events.delivered, events.delivered_base)
    _feed(h, *(tuple(r) for r in events.records))


def _decisions(h: hashlib._Hash, d: object) -> None:
    if d is None:
        _feed(h, None)
        return
    _feed(h, d.tick, d.time, d.method, d.action_space, d.learning, d.rows, d.robot_ids)
    _feed(h, d.stage, d.sensor_state, d.full_state, d.votes, d.distribution, d.action)
    _feed(h, d.robots_in_collision, d.previous_valid, d.previous_collision_time)
    _feed(h, d.previous_productive_time, d.previous_reward)


def run_case(
    arena: str,
    overrides: dict,
    robots: int,
    worlds: int,
    seed: int,
    ticks: int,
    world_overrides: dict | None = None,
) -> str:
    """The sha256 (hex) of one world + robots run."""
    world_config = load_world_config(arena=arena)
    if world_overrides:
        world_config = with_overrides(world_config, world_overrides, "digest")
    config = with_overrides(RobotConfig(), overrides, "digest") if overrides else RobotConfig()
    geometry = ArenaGeometry.from_arena(world_config.arena)
    seeds = list(range(seed, seed + worlds))
    world = WorldBatch(world_config, robots, worlds)
    obs, _ = world.reset(seeds=seeds)
    batch = RobotBatch.for_worlds(config, geometry, seeds, robots, dt=world_config.dt)
    h = hashlib.sha256()
    _observation(h, obs)
    for tick in range(ticks):
        if tick == ticks // 2:
            batch.learning = False  # the greedy evaluation path too
            batch.reset_counters()
        command = batch.act(obs)
        _feed(h, command.linear, command.angular, command.led)
        _decisions(h, batch.decisions)
        obs, events = world.step(command)
        _observation(h, obs)
        _events(h, events)
    for name, table in sorted(batch.learner_arrays().items()):
        _feed(h, name, table)
    counters = batch.counters()
    _feed(h, counters.stages, counters.completed, counters.collision_time)
    _feed(h, counters.productive_time, counters.reward)
    _feed(h, world.pose, world.pucks, world.delivered, world.carrying, world.led)
    return h.hexdigest()


def world_only(
    robots: int,
    worlds: int,
    ticks: int,
    seed: int,
    threads: int = 1,
    overrides: dict | None = None,
) -> str:
    """The sha256 of a random-walk run of the world alone (as bench_world's controller)."""
    config = load_world_config(arena="arena1")
    if threads > 1:
        config = with_overrides(config, {"physics.threads": threads}, "digest")
    if overrides:
        config = with_overrides(config, overrides, "digest")
    world = WorldBatch(config, robots, worlds)
    obs, _ = world.reset(seeds=[seed + w for w in range(worlds)])
    rows = robots * worlds
    rng = np.random.default_rng(seed)
    speed = np.full(rows, config.robot.max_linear)
    led = np.ones(rows, dtype=np.uint8)
    turn = np.zeros(rows)
    h = hashlib.sha256()
    _observation(h, obs)
    for _ in range(ticks):
        turn = np.where(rng.random(rows) < 0.1, rng.uniform(-2.0, 2.0, rows), turn)
        led = (led % 3 + 1).astype(np.uint8)
        obs, events = world.step(Command(speed, turn, led))
        _observation(h, obs)
        _events(h, events)
    _feed(h, world.pose, world.pucks, world.delivered)
    return h.hexdigest()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ticks", type=int, default=2000)
    parser.add_argument("--save", help="write the digests to this file")
    parser.add_argument("--check", help="compare with digests saved in this file")
    parser.add_argument("--quick", action="store_true", help="only the first three cases")
    args = parser.parse_args(argv)
    if args.ticks < 1:
        parser.error("--ticks must be positive")
    print(describe(), flush=True)  # digests depend on no CPU, but a check names its machine
    lines = []
    cases = CASES[:3] if args.quick else CASES
    for name, arena, overrides, robots, worlds, seed in cases:
        start = time.perf_counter()
        digest = run_case(arena, overrides, robots, worlds, seed, args.ticks)
        lines.append(f"{name} {args.ticks} {digest}")
        print(lines[-1], f"({time.perf_counter() - start:.1f} s)", flush=True)
    for robots, worlds, threads in ((100, 1, 1), (36, 4, 1), (20, 5, 2)):
        digest = world_only(robots, worlds, args.ticks, 1, threads)
        lines.append(f"world-only-{worlds}x{robots}-threads{threads} {args.ticks} {digest}")
        print(lines[-1], flush=True)
    if not args.quick:
        for name, overrides, robots, worlds, seed in READING_CASES:
            digest = world_only(robots, worlds, args.ticks, seed, 1, overrides)
            lines.append(f"{name} {args.ticks} {digest}")
            print(lines[-1], flush=True)
        for name, arena, over, world_over, robots, worlds, seed in ROBOT_READING_CASES:
            digest = run_case(arena, over, robots, worlds, seed, args.ticks, world_over)
            lines.append(f"{name} {args.ticks} {digest}")
            print(lines[-1], flush=True)
    if args.save:
        Path(args.save).write_text("\n".join(lines) + "\n")
    if args.check:
        saved = set(Path(args.check).read_text().split("\n")) - {""}
        missing = [line for line in lines if line not in saved]
        for line in missing:
            print("DIFFERS:", line)
        print("digests", "MATCH" if not missing else f"DIFFER in {len(missing)} case(s)")
        return 1 if missing else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
