"""Stage and reward bookkeeping on scripted sensor sequences (no world).

dt = 0.1 s and an avoidance action runs 1.5 s (15 ticks), so a stage begun at
tick t can be followed by the next one at tick t + 15 at the earliest.
"""

from __future__ import annotations

import numpy as np
import pytest

from swarm_contracts.configio import with_overrides
from swarm_rl import registry, rewards
from swarm_rl.config import RewardConfig, RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch
from swarm_rl.testing import DT, clear_observation, sense

GEOMETRY = ArenaGeometry(1.2247, [[0.61, 0.61]], [0.15])


def run(script: dict[int, list[tuple[int, float]]], ticks: int, method="modular", **over):
    """Run one robot; script[tick] lists (sensor, neighbour heading) of robots 0.02 m away."""
    config = with_overrides(RobotConfig(), {"method.name": method, **over})
    robot = RobotBatch(config, GEOMETRY, [1], [0], dt=DT)
    decisions = []
    for tick in range(ticks):
        obs = clear_observation(1, tick)
        for sensor, heading in script.get(tick, []):
            sense(obs, 0, sensor, 0.02, heading=heading)
        robot.act(obs)
        if robot.decisions is not None:
            decisions.extend(robot.decisions.records())
    return robot, decisions


def blocked_during(ticks, *sensors):
    return {t: [(s, 0.5 + s) for s in sensors] for t in ticks}


def test_collision_that_starts_and_clears():
    script = blocked_during(range(10, 13), 0)
    script.update(blocked_during([40], 0))
    robot, d = run(script, 50)
    assert [(r.tick, r.stage) for r in d] == [(10, 0), (40, 1)]
    assert not d[0].previous_valid and np.isnan(d[0].previous_reward)
    assert d[0].robots_in_collision == 2
    assert d[1].previous_valid
    assert d[1].previous_collision_time == pytest.approx(0.3)  # clear at tick 13
    assert d[1].previous_productive_time == pytest.approx(2.7)  # 13 -> 40
    # Eq. 3, alpha = beta = 1, n = 2, Cbar = C: 2.7 - 0.3 - 1 * 2 * 0.3
    assert d[1].previous_reward == pytest.approx(1.8)
    c = robot.counters()
    assert c.stages.tolist() == [2] and c.completed.tolist() == [1]
    assert c.mean_collision_time[0] == pytest.approx(0.3)
    assert c.mean_productive_time[0] == pytest.approx(2.7)


def test_collision_that_persists_starts_a_stage_each_action_time():
    _robot, d = run(blocked_during(range(10, 50), 0, 1), 50)
    assert [r.tick for r in d] == [10, 25, 40]
    for r in d[1:]:
        assert r.previous_collision_time == pytest.approx(1.5)
        assert r.previous_productive_time == 0.0
        # one neighbour seen in sensors 0 and 1 with different headings: n = 3
        assert r.previous_reward == pytest.approx(-1.5 - 2 * 2 * 1.5)
    assert all(r.robots_in_collision == 3 for r in d)


def test_same_robot_in_two_sectors_counts_once():
    _, d = run({10: [(0, 0.7), (1, 0.7)]}, 12)
    assert d[0].robots_in_collision == 2


def test_chained_collisions_wait_for_the_running_action():
    script = blocked_during(range(10, 13), 0)  # stage 0 at 10, clear at 13
    script.update(blocked_during(range(20, 31), 2))  # blocked again while acting
    robot, d = run(script, 60, **{"avoidance.end": "time", "avoidance.collision_ends": "clear"})
    # the action of stage 0 runs until tick 25; stage 1 begins then
    assert [r.tick for r in d] == [10, 25]
    assert d[1].previous_collision_time == pytest.approx(0.3)
    assert d[1].previous_productive_time == pytest.approx(1.2)  # 13 -> 25
    c = robot.counters()
    assert c.completed.tolist() == [1]  # stage 1 (clear at 31) never closed


def test_stage_that_clears_late_has_no_productive_time_until_clear():
    script = blocked_during(range(10, 32), 0)  # stage 0 at 10, stage 1 at 25, clear at 32
    script.update(blocked_during([50], 4))
    _, d = run(script, 60)
    assert [r.tick for r in d] == [10, 25, 50]
    assert d[2].previous_collision_time == pytest.approx(0.7)  # 25 -> 32
    assert d[2].previous_productive_time == pytest.approx(1.8)  # 32 -> 50


def test_walls_never_start_a_stage():
    config = RobotConfig()
    robot = RobotBatch(config, GEOMETRY, [1], [0], dt=DT)
    for tick in range(30):
        obs = sense(clear_observation(1, tick), 0, 0, 0.01, kind=2)
        robot.act(obs)
        assert robot.decisions is None
    assert robot.counters().stages.tolist() == [0]


def test_decision_records_carry_states_votes_and_distribution():
    _, d = run({10: [(0, 0.0), (3, 2.4)]}, 11, **{"method.state": "extended"})
    r = d[0]
    # extended: 1 + round(heading / 45 deg) mod 8 -> heading 0 -> 1, 2.4 rad (137.5 deg) -> 4
    assert r.sensor_state == (1, 0, 0, 4, 0, 0, 0, 0)
    assert r.full_state == 0b1001
    assert len(r.votes) == 8 and r.votes[1:3] == (1, 2)
    assert sum(r.distribution) == pytest.approx(1.0)
    assert r.method == "modular" and r.action_space == "vectorial" and r.learning


@pytest.mark.parametrize("kind", ["delta", "omega", "ei"])
def test_reward_kinds_reach_the_records(kind):
    script = blocked_during(range(10, 13), 0)
    script.update(blocked_during([40], 0))
    _, d = run(script, 41, **{"reward.kind": kind})
    expected = {"delta": 1.8, "omega": 2.7 - 0.3, "ei": 0.3 / 3.0}[kind]
    assert d[1].previous_reward == pytest.approx(expected)


def test_reward_functions():
    c, p, n = np.array([1.0, 2.0]), np.array([3.0, 0.0]), np.array([1, 3])
    config = RewardConfig(alpha=0.5, beta=2.0)
    # beta P - alpha C - (n - 1)(alpha + beta) C
    assert rewards.reward(config, c, p, n).tolist() == [5.5, -11.0]
    assert rewards.omega(c, p).tolist() == [2.0, -2.0]
    assert rewards.ei(c, p).tolist() == [0.25, 1.0]
    ei = RewardConfig(kind="ei")
    assert rewards.utility(ei, np.array([0.25])).tolist() == [-0.25]


@pytest.mark.parametrize("method", registry.learning_names())
def test_tables_change_while_learning_and_not_in_evaluation(method):
    script = {}
    for start in range(10, 400, 40):
        script.update(blocked_during(range(start, start + 3), start % 8))
    robot, d = run(script, 400, method)
    learned = {k: v.copy() for k, v in robot.learner_arrays().items()}
    assert any(np.any(v != 0) & np.all(np.isfinite(v)) for v in learned.values())

    frozen = RobotBatch(robot.config, GEOMETRY, [1], [0], learning=False, dt=DT)
    for name, arr in frozen.learner_arrays().items():
        arr[...] = learned[name]
    for tick in range(400):
        obs = clear_observation(1, tick)
        for sensor, heading in script.get(tick, []):
            sense(obs, 0, sensor, 0.02, heading=heading)
        frozen.act(obs)
        if frozen.decisions is not None:
            assert not frozen.decisions.learning
    assert frozen.counters().completed[0] == len(d) - 1
    for name, arr in frozen.learner_arrays().items():
        assert np.array_equal(arr, learned[name]), name


def test_n_counts_runs_of_one_heading_as_one_robot():
    from swarm_rl.states import robots_in_collision

    block = np.zeros((4, 8), dtype=bool)
    heading = np.full((4, 8), np.nan)
    block[0, [7, 0]] = True  # one robot across the 315/0 degree boundary
    heading[0, [7, 0]] = 0.4
    block[1, [1, 2, 3]] = True  # one robot over three sectors, another beside it
    heading[1, [1, 2]] = -1.0
    heading[1, 3] = 2.0
    block[2, [0, 4]] = True  # two robots that happen to share a heading, apart
    heading[2, [0, 4]] = 1.5
    heading[3, 2] = 0.1  # a robot beyond the collision radius does not count
    assert robots_in_collision(block, heading).tolist() == [2, 3, 3, 1]
