"""The controller's brain (issue 14, thin nodes): one shape for a robot alone and a hosted batch.

No DDS, no rclpy node: the observations are built as the arena builds them
(`sim_world.ros.conversions`), the arena's announcement as in
test_ros_arena_terms, and the node's publishers are lists.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from swarm_msgs.msg import Announce, RobotCommand

from sim_world import World, load_world_config
from sim_world.ros.conversions import ScanGeometry, observation_message
from swarm_contracts.types import Command
from swarm_rl.config import load_robot_config
from swarm_rl.robot import RobotBatch
from swarm_rl.ros.announcer import arena_terms
from swarm_rl.ros.brain import Brain

SEED, SCAN = 3, ScanGeometry(0.0, 1.0)
WORLD = load_world_config(None, "arena1")
TERMS = arena_terms(Announce(role=Announce.ROLE_ARENA, run=5, node="/arena",
                             settings=json.dumps(WORLD.model_dump(mode="json"))))  # fmt: skip


class Node:
    """What a ControllerNode attaches: its reply and its two publishers, as lists."""

    def __init__(self, brain: Brain, robot: int) -> None:
        self.commands: list[tuple[int, float, float, int]] = []
        self.decisions: list[tuple[int, int]] = []
        brain.attach(robot, RobotCommand(sender=robot + 1), self._command, self._decision)

    def _command(self, msg) -> None:  # the reply is refilled every tick: keep its values
        assert msg.sender
        self.commands.append((msg.tick, msg.twist.linear.x, msg.twist.angular.z, msg.led_state))

    def _decision(self, msg) -> None:
        self.decisions.append((msg.robot_id, msg.tick))


def _brain(ids: list[int], **kwargs) -> tuple[Brain, list[Node]]:
    brain = Brain(load_robot_config(), SEED, ids, learning=True, **kwargs)
    nodes = [Node(brain, robot) for robot in ids]
    brain.new_run(5, TERMS, restarted=False)
    return brain, nodes


def _messages(observation, robots: int) -> list:
    return [observation_message(observation, row, row, SCAN) for row in range(robots)]


def _command(nodes: list[Node]) -> Command:
    rows = [node.commands[-1] for node in nodes]
    return Command(linear=np.array([r[1] for r in rows]), angular=np.array([r[2] for r in rows]),
                   led=np.array([r[3] for r in rows], dtype=np.uint8))  # fmt: skip


def test_a_brain_of_one_acts_at_once_as_the_robot_core_does() -> None:
    brain, (node,) = _brain([0])
    core = RobotBatch(load_robot_config(), TERMS.geometry, [SEED], [0], dt=TERMS.dt)
    world = World(WORLD, 1)
    observation, _ = world.reset(seed=SEED)
    for tick in range(200):
        (msg,) = _messages(observation, 1)
        brain.offer(0, msg)
        assert len(node.commands) == tick + 1 and node.commands[-1][0] == tick
        expected = core.act(observation)
        command = (float(expected.linear[0]), float(expected.angular[0]), int(expected.led[0]))
        assert node.commands[-1][1:] == command
        observation, _ = world.step(_command([node]))
    assert brain.thinking.ticks == 200


def test_a_brain_of_three_acts_when_all_three_arrived_as_three_brains_of_one() -> None:
    brain, nodes = _brain([0, 1, 2])
    alone = [_brain([robot]) for robot in range(3)]
    world = World(WORLD, 3)
    observation, _ = world.reset(seed=SEED)
    for tick in range(500):
        msgs = _messages(observation, 3)
        for robot in (2, 0):  # in any order: nothing until the last one
            brain.offer(robot, msgs[robot])
            assert [len(node.commands) for node in nodes] == [tick] * 3
        brain.offer(1, msgs[1])
        assert [node.commands[-1][0] for node in nodes] == [tick] * 3
        for robot, (single, (node,)) in enumerate(alone):
            single.offer(robot, msgs[robot])
            assert node.commands[-1] == nodes[robot].commands[-1]  # bit for bit
        observation, _ = world.step(_command(nodes))
    assert brain.thinking.ticks == 500
    for robot, (_, (node,)) in enumerate(alone):
        assert nodes[robot].decisions == node.decisions  # each record to its own robot
        assert {who for who, _ in node.decisions} <= {robot}
    assert any(node.decisions for node in nodes)


@pytest.mark.parametrize("ids", [[0], [0, 1, 2]])
def test_a_repeated_tick_gets_the_same_command_without_thinking(ids: list[int]) -> None:
    brain, nodes = _brain(ids)
    world = World(WORLD, len(ids))
    first, _ = world.reset(seed=SEED)
    msgs = _messages(first, len(ids))
    for robot in ids:
        brain.offer(robot, msgs[robot])
    answered = nodes[0].commands[-1]
    brain.offer(0, msgs[0])  # robot 0's answer was late: the arena re-sends its observation
    assert nodes[0].commands == [answered] * 2 and brain.thinking.ticks == 1
    second, _ = world.step(_command(nodes))
    newer = _messages(second, len(ids))
    if len(ids) > 1:
        brain.offer(ids[-1], newer[-1])  # tick 1 begins for one robot, robot 0 re-sent again
        brain.offer(0, msgs[0])
        assert nodes[0].commands == [answered] * 3 and brain.thinking.ticks == 1
    for robot in ids[:-1] or ids:  # the rest of tick 1
        brain.offer(robot, newer[robot])
    assert brain.thinking.ticks == 2 and all(node.commands[-1][0] == 1 for node in nodes)
    brain.offer(0, msgs[0])  # older than the last answer: ignored, counted
    assert brain.stale == 1 and brain.thinking.ticks == 2


def test_an_incomplete_tick_is_dropped_when_the_next_begins() -> None:
    brain, nodes = _brain([0, 1, 2])
    world = World(WORLD, 3)
    first, _ = world.reset(seed=SEED)
    msgs = _messages(first, 3)
    brain.offer(0, msgs[0])
    brain.offer(1, msgs[1])  # robot 2's observation of tick 0 is lost
    later = _messages(first, 3)
    for msg in later:
        msg.tick = 1
    for robot in range(3):
        brain.offer(robot, later[robot])
    assert [node.commands for node in nodes] == [[node.commands[0]] for node in nodes]
    assert [node.commands[0][0] for node in nodes] == [1, 1, 1] and brain.thinking.ticks == 1
    brain.offer(2, msgs[2])  # tick 0 arrives at last: too late, nothing happens
    assert brain.thinking.ticks == 1 and [len(node.commands) for node in nodes] == [1, 1, 1]


@pytest.mark.parametrize("layout", [[[0], [1], [2]], [[0, 1, 2]]], ids=["alone", "batch"])
def test_a_new_run_resets_the_run_and_keeps_what_was_learned(layout: list[list[int]]) -> None:
    brains = [_brain(ids) for ids in layout]  # three robots, that they meet and learn
    (brain, nodes), ids = brains[0], layout[0]
    everyone = [node for _, group in brains for node in group]
    world = World(WORLD, 3)

    def run(ticks: int) -> None:
        observation, _ = world.reset(seed=SEED)
        for _ in range(ticks):
            msgs = _messages(observation, 3)
            for (one, _), group in zip(brains, layout, strict=True):
                for robot in group:
                    one.offer(robot, msgs[robot])
            observation, _ = world.step(_command(everyone))

    run(500)
    learned = {name: array.copy() for name, array in brain.batch.learner_arrays().items()}
    fresh = Brain(load_robot_config(), SEED, ids, learning=True)
    assert any(not np.array_equal(array, fresh.batch.learner_arrays()[name])
               for name, array in learned.items())  # fmt: skip
    for one, _ in brains:
        one.new_run(9, TERMS, restarted=True)
    assert brain.run == 9 and brain.last == [None] * len(ids) and brain.tick == -1
    for name, array in brain.batch.learner_arrays().items():
        np.testing.assert_array_equal(array, learned[name])
    for node in everyone:
        node.commands.clear()
    run(5)  # the new run counts from tick 0 again, and is answered
    assert [[c[0] for c in node.commands] for node in nodes] == [list(range(5))] * len(ids)
    brain.new_run(9, TERMS, restarted=True)  # the same run through another node: nothing
    assert brain.tick == 4 and all(last.tick == 4 for last in brain.last)


def test_the_brain_saves_on_its_schedule_and_once_for_all_its_robots(tmp_path) -> None:
    from swarm_rl.persistence import read

    out = tmp_path / "p_0-2.npz"
    brain, nodes = _brain([0, 1, 2], policy_out=str(out), save_period=1.0)
    world = World(WORLD, 3)
    observation, _ = world.reset(seed=SEED)
    for tick in range(12):
        for robot, msg in enumerate(_messages(observation, 3)):
            brain.offer(robot, msg)
            assert out.is_file() == (tick * TERMS.dt >= 1.0)  # before tick 10 is thought
        observation, _ = world.step(_command(nodes))
    header, _ = read(out)
    assert header["robots"] == 3 and header["robot_ids"] == [0, 1, 2]
