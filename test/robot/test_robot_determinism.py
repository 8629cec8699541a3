"""One seed gives one run (a robot alone as in a batch, for every method:
test_robot_methods_conformance.py)."""

from __future__ import annotations

import numpy as np

from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch
from swarm_rl.testing import DT, scripted_observation, select_rows

GEOMETRY = ArenaGeometry(1.2247, [[0.61, 0.61]], [0.15])


def test_different_seeds_give_different_runs():
    config = RobotConfig()
    runs = []
    for seed in (1, 2):
        robot = RobotBatch(config, GEOMETRY, [seed], [0], dt=DT)
        observations = (select_rows(scripted_observation(t, 6), [0]) for t in range(200))
        runs.append([robot.act(obs).angular[0] for obs in observations])
    assert runs[0] != runs[1]


def test_float32_messages_give_the_same_commands():
    """ROS carries ranges and headings as float32: the robot must act the same on them."""
    from dataclasses import replace

    from sim_world import World, load_world_config

    world_config = load_world_config(arena="arena1")
    geometry = ArenaGeometry.from_arena(world_config.arena)
    world = World(world_config, 12)
    obs, _ = world.reset(seed=5)
    direct = RobotBatch(RobotConfig(), geometry, [5] * 12, np.arange(12), dt=world_config.dt)
    via_messages = RobotBatch(RobotConfig(), geometry, [5] * 12, np.arange(12), dt=world_config.dt)
    stages = 0
    for _ in range(1500):
        cmd = direct.act(obs)
        rounded = replace(
            obs,
            ranges=obs.ranges.astype(np.float32).astype(float),
            neighbour_heading=obs.neighbour_heading.astype(np.float32).astype(float),
        )
        other = via_messages.act(rounded)
        assert np.array_equal(cmd.linear, other.linear)
        assert np.array_equal(cmd.angular, other.angular)
        assert np.array_equal(cmd.led, other.led)
        stages += 0 if direct.decisions is None else len(direct.decisions)
        obs, _ = world.step(cmd)
    assert stages > 100
