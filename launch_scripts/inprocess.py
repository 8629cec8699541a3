"""The same swarm run without ROS: world and robots in one process, for comparison.

``python -m launch_scripts.inprocess --robots 4 --seed 11 --duration 30 --out ref.npz``

Runs `sim_world.World` and one `swarm_rl.RobotBatch` of all robots exactly as
the ROS run does (same seeds, same tick order) and writes ``pose (T, N, 3)``
and ``delivered (T,)`` (pucks delivered by the end of each tick) to an
``.npz``, with every stage's ``decision_robot``, ``decision_action`` and
``decision_votes`` in tick order. With ``--as-messages`` every observation first goes through the
rounding the ROS messages apply (sensor ranges and neighbour headings are
float32 in swarm_msgs/RobotObservation), so a ROS run must equal it bit for
bit; without it, it equals a ROS run only if the world's readings are
already float32 values.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from sim_world import load_world_config
from sim_world.backend import make_world
from swarm_contracts.configio import with_overrides
from swarm_rl.config import load_robot_config
from swarm_rl.robot import ArenaGeometry, RobotBatch


def as_messages(observation):
    """`observation` with the float32 rounding of the RobotObservation message applied."""

    def f32(a: np.ndarray) -> np.ndarray:
        return np.asarray(a, dtype=np.float32).astype(float)

    return dataclasses.replace(
        observation,
        ranges=f32(observation.ranges),
        neighbour_heading=f32(observation.neighbour_heading),
    )


def run(
    robots: int,
    seed: int,
    ticks: int,
    *,
    method: str = "modular",
    arena: str = "arena1",
    learning: bool = True,
    messages: bool = False,
    arithmetic: str | None = None,
    decisions: list | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Poses ``(ticks, robots, 3)`` of ticks 0..ticks-1 and deliveries by each tick's end.

    `decisions`, if given, receives one (robot id, action, votes) per stage, in tick order.
    """
    config = load_world_config(None, arena)
    settings = {"method.name": method}
    if arithmetic:
        settings["ucb.arithmetic"] = arithmetic
    robot_config = with_overrides(load_robot_config(), settings)
    world = make_world(config, robots)
    observation, _ = world.reset(seed=seed)
    brain = RobotBatch(
        robot_config, ArenaGeometry.from_arena(config.arena), [seed] * robots,
        list(range(robots)), dt=config.dt, learning=learning,
    )  # fmt: skip
    poses = np.empty((ticks, robots, 3))
    delivered = np.empty(ticks, dtype=np.int64)
    total = 0
    for tick in range(ticks):
        poses[tick] = observation.pose
        seen = as_messages(observation) if messages else observation
        observation, events = world.step(brain.act(seen))
        made = brain.decisions
        if decisions is not None and made is not None:
            votes = made.votes if made.votes is not None else np.zeros((len(made.rows), 0))
            ids, action = made.robot_ids.tolist(), made.action.tolist()
            decisions += zip(ids, action, votes.tolist(), strict=True)
        total += int(np.count_nonzero(events.delivered))
        delivered[tick] = total
    return poses, delivered


def main(argv: list[str] | None = None) -> None:
    """Entry point: run and write the ``.npz``."""
    parser = argparse.ArgumentParser(
        prog="python -m launch_scripts.inprocess", description=__doc__
    )
    parser.add_argument("--robots", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--duration", type=float, default=30.0, help="simulated seconds")
    parser.add_argument("--method", default="modular")
    parser.add_argument("--arena", default="arena1")
    parser.add_argument("--learning", choices=("on", "off"), default="on")
    parser.add_argument("--as-messages", action="store_true", help="round as the messages do")
    parser.add_argument("--arithmetic", help="modular learner: float or fixed (robot.yaml)")
    parser.add_argument("--out", type=Path, required=True)
    options = parser.parse_args(argv)
    dt = load_world_config(None, options.arena).dt
    made: list = []
    poses, delivered = run(
        options.robots, options.seed, round(options.duration / dt), method=options.method,
        arena=options.arena, learning=options.learning == "on", messages=options.as_messages,
        arithmetic=options.arithmetic, decisions=made,
    )  # fmt: skip
    robot = np.array([d[0] for d in made], dtype=np.int64)
    action = np.array([d[1] for d in made], dtype=np.int64)
    votes = np.array([d[2] for d in made], dtype=np.int64).reshape(len(made), -1)
    np.savez(
        options.out, pose=poses, delivered=delivered,
        decision_robot=robot, decision_action=action, decision_votes=votes,
    )  # fmt: skip
    print(f"{len(poses)} ticks, {int(delivered[-1]) if len(delivered) else 0} pucks delivered")


if __name__ == "__main__":
    main()
