"""A robot behaves the same alone and in a batch; one seed gives one run."""

from __future__ import annotations

import numpy as np
import pytest

from sim_world.configio import with_overrides
from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch
from swarm_rl.testing import FakeObservation, clear_observation, sense

GEOMETRY = ArenaGeometry(1.2247, [[0.61, 0.61]], [0.15])
SEEDS = [4, 11]
ROBOTS = 3


def script(tick: int) -> FakeObservation:
    """Observations for 2 worlds x 3 robots, rows world-major, independent of commands."""
    rng = np.random.default_rng(1000 + tick)
    obs = clear_observation(len(SEEDS) * ROBOTS, tick)
    obs.pose[:] = rng.uniform([0.1, 0.1, -np.pi], [1.1, 1.1, np.pi], obs.pose.shape)
    obs.carrying[:] = rng.random(len(obs.carrying)) < 0.4
    for row in range(len(obs.carrying)):
        if rng.random() < 0.35:
            sense(obs, row, int(rng.integers(8)), 0.02, heading=rng.uniform(-3, 3), led=2)
        if rng.random() < 0.15:
            sense(obs, row, int(rng.integers(8)), 0.02, kind=2)
    return obs


def rows_of(obs: FakeObservation, rows: list[int]) -> FakeObservation:
    return FakeObservation(
        obs.tick,
        obs.time,
        obs.ranges[rows],
        obs.kinds[rows],
        obs.neighbour_heading[rows],
        obs.neighbour_state[rows],
        obs.pose[rows],
        obs.carrying[rows],
    )


@pytest.mark.parametrize(
    "method",
    [
        "random",
        "dynamic_window",
        "modular",
        "r_learning",
        "q_learning_ct",
        "r_learning_algorithmic",
    ],
)
def test_a_robot_alone_behaves_as_in_the_batch(method):
    config = with_overrides(RobotConfig(), {"method.name": method})
    batch = RobotBatch.for_worlds(config, GEOMETRY, SEEDS, ROBOTS)
    assert batch.streams.seeds.tolist() == [4, 4, 4, 11, 11, 11]
    assert batch.robot_ids.tolist() == [0, 1, 2, 0, 1, 2]
    alone = {row: RobotBatch(config, GEOMETRY, [SEEDS[row // 3]], [row % 3]) for row in (1, 5)}
    decisions = 0
    for tick in range(600):  # more than two 256-tick blocks of draws
        obs = script(tick)
        cmd = batch.act(obs)
        if batch.decisions is not None:
            decisions += len(batch.decisions)
        for row, robot in alone.items():
            single = robot.act(rows_of(obs, [row]))
            assert single.linear[0] == cmd.linear[row]
            assert single.angular[0] == cmd.angular[row]
            assert single.led[0] == cmd.led[row]
    assert decisions > 100
    for row, robot in alone.items():
        for name, arr in robot.learner_arrays().items():
            assert np.array_equal(arr[0], batch.learner_arrays()[name][row])


def test_different_seeds_give_different_runs():
    config = RobotConfig()
    runs = []
    for seed in (1, 2):
        robot = RobotBatch(config, GEOMETRY, [seed], [0])
        runs.append([robot.act(rows_of(script(t), [0])).angular[0] for t in range(200)])
    assert runs[0] != runs[1]


def test_float32_messages_give_the_same_commands():
    """ROS carries ranges and headings as float32: the robot must act the same on them."""
    from dataclasses import replace

    from sim_world import World, load_world_config

    world_config = load_world_config(arena="arena1")
    geometry = ArenaGeometry.from_arena(world_config.arena)
    world = World(world_config, 12)
    obs, _ = world.reset(seed=5)
    direct = RobotBatch(RobotConfig(), geometry, [5] * 12, np.arange(12))
    via_messages = RobotBatch(RobotConfig(), geometry, [5] * 12, np.arange(12))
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
