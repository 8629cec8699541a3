"""The foraging state machine and the action spaces, on hand-made observations."""

from __future__ import annotations

import numpy as np
import pytest

from swarm_contracts.configio import with_overrides
from swarm_rl import actions
from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch
from swarm_rl.states import extended_states, full_state
from swarm_rl.testing import DT, clear_observation, sense

GEOMETRY = ArenaGeometry(1.2247, [[0.3, 0.3], [0.9, 0.9]], [0.15, 0.15])


def same_angle(a, b) -> bool:
    return bool(np.all(np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))) < 1e-9))


def robot(method="modular", **over) -> RobotBatch:
    config = with_overrides(RobotConfig(), {"method.name": method, **over})
    return RobotBatch(config, GEOMETRY, [2], [0], dt=DT)


def test_carrying_robot_heads_for_the_nearest_base():
    for pose, base in (([1.0, 0.7, 0.0], [0.9, 0.9]), ([0.2, 0.5, 0.0], [0.3, 0.3])):
        r = robot()
        obs = clear_observation(1, 0, pose=np.array([pose]))
        obs.carrying[:] = True
        cmd = r.act(obs)
        bearing = np.arctan2(base[1] - pose[1], base[0] - pose[0])
        assert r.foraging.target[0] == pytest.approx(bearing)
        assert np.sign(cmd.angular[0]) == np.sign(bearing)
        assert cmd.led[0] == 2


def test_aligned_robot_drives_at_cruise_speed_and_turns_in_place_otherwise():
    r = robot()
    obs = clear_observation(1, 0, pose=np.array([[0.2, 0.3, 0.0]]))
    obs.carrying[:] = True  # base (0.3, 0.3) straight ahead
    cmd = r.act(obs)
    assert cmd.linear[0] == pytest.approx(0.1) and cmd.angular[0] == pytest.approx(0.0)
    obs = clear_observation(1, 1, pose=np.array([[0.4, 0.3, 0.0]]))
    obs.carrying[:] = True  # base behind: turn in place, at most max_angular_speed
    cmd = r.act(obs)
    limit = RobotConfig().foraging.max_angular_speed
    assert cmd.linear[0] == 0.0 and abs(cmd.angular[0]) == pytest.approx(limit)


def test_wander_is_a_random_walk_at_cruise_speed():
    r = robot()
    turns, headings = 0, []
    for tick in range(2000):
        before = r.foraging.target[0]
        cmd = r.act(clear_observation(1, tick, pose=np.array([[0.6, 0.6, before]])))
        turns += r.foraging.target[0] != before
        headings.append(r.foraging.target[0])
        assert cmd.led[0] == 1
    # one new heading per tick with probability 0.1, within +-90 degrees
    assert 150 < turns < 250
    steps = np.abs(np.angle(np.exp(1j * np.diff(headings))))
    assert steps.max() <= np.pi / 2 + 1e-9
    assert np.ptp(headings) > np.pi  # it wanders all round


def test_wall_ahead_turns_the_robot_back_at_a_random_angle():
    backs = []
    for seed in range(40):
        r = RobotBatch(RobotConfig(), GEOMETRY, [seed], [0], dt=DT)
        obs = sense(clear_observation(1, 0, pose=np.array([[0.6, 0.6, 0.0]])), 0, 0, 0.03, 2)
        cmd = r.act(obs)
        assert r.decisions is None  # walls never start a stage
        assert cmd.linear[0] == 0.0  # turns in place first
        backs.append(r.foraging.target[0])
        # the escape heading is held while the wall is still sensed
        r.act(sense(clear_observation(1, 1, pose=np.array([[0.6, 0.6, 0.5]])), 0, 0, 0.03, 2))
        assert r.foraging.target[0] == backs[-1]
    away = np.abs(np.angle(np.exp(1j * (np.array(backs) - np.pi))))
    assert away.max() <= np.radians(60) + 1e-9
    assert np.ptp(away) > np.radians(20)


def test_wall_behind_is_ignored():
    r = robot()
    obs = sense(clear_observation(1, 0, pose=np.array([[0.6, 0.6, 0.0]])), 0, 4, 0.01, 2)
    r.act(obs)
    assert r.foraging.hold_end[0] < 0


def test_avoiding_robot_shows_it_and_follows_its_action():
    r = robot("dynamic_window", **{"avoidance.end": "time"})
    obs = sense(clear_observation(1, 0, pose=np.array([[0.6, 0.6, 0.0]])), 0, 0, 0.02)
    cmd = r.act(obs)
    # dynamic window: sector 0 is blocked, sector 1 (45 deg) is the closest free one
    assert r.decisions.action[0] == 1 and r.foraging.target[0] == pytest.approx(np.pi / 4)
    assert cmd.led[0] == 3
    for tick in range(1, 15):
        assert r.act(clear_observation(1, tick, pose=np.array([[0.6, 0.6, 0.0]]))).led[0] == 3
    assert r.act(clear_observation(1, 15, pose=np.array([[0.6, 0.6, 0.0]]))).led[0] == 1


def test_repel_points_away_from_the_sensed_robots():
    kinds = np.zeros((3, 8), dtype=np.uint8)
    kinds[0, 0] = 1  # ahead -> turn around
    kinds[1, [1, 2]] = 1  # 45 and 90 deg -> away: 67.5 + 180 deg
    heading = actions.repel(kinds)
    assert same_angle(heading[0], np.pi)
    assert same_angle(heading[1], np.radians(67.5 - 180))
    assert same_angle(heading[2], np.pi)  # nobody sensed: turn around


def test_dynamic_window_prefers_straight_then_nearest_free():
    ranges = np.full((4, 8), np.inf)
    ranges[1, 0] = 0.05
    ranges[2, [0, 1]] = 0.05
    ranges[3, :] = 0.05
    ranges[3, 5] = 0.09
    assert actions.dynamic_window(ranges, 0.1).tolist() == [0, 1, 7, 5]


def test_aggression_more_invested_robot_holds_its_course():
    block = np.zeros((4, 8), dtype=bool)
    block[:, 0] = True
    kinds = block.astype(np.uint8)
    theirs = np.array([[1] + [0] * 7, [2] + [0] * 7, [2] + [0] * 7, [2] + [0] * 7], np.uint8)
    carrying = np.array([True, False, True, True])
    course = np.full(4, 0.3)
    coin = np.array([0.9, 0.1, 0.1, 0.9])
    heading = actions.aggression(block, kinds, theirs, carrying, course, coin)
    # carrying vs searching: hold; searching vs carrying: yield (repel: pi);
    # carrying vs carrying: the robot's own coin decides
    assert same_angle(heading, [0.3, np.pi, 0.3, np.pi])


def test_state_encodings():
    block = np.array([[True, False, False, True, False, False, False, True]])
    heading = np.array([[0.0, np.nan, 1.0, -np.pi / 4 - 0.1, 0.0, 0.0, 0.0, np.pi]])
    assert full_state(block).tolist() == [1 + 8 + 128]
    assert extended_states(block, heading).tolist() == [[1, 0, 0, 8, 0, 0, 0, 5]]


def test_extended_state_needs_the_modular_method():
    with pytest.raises(ValueError, match="only for the modular method"):
        robot("r_learning", **{"method.state": "extended"})


def test_bad_observations_are_clear_errors():
    r = robot()
    obs = clear_observation(2, 0)
    with pytest.raises(ValueError, match=r"must be \(1, 8\)"):
        r.act(obs)
    obs = clear_observation(1, 3, dt=0.05)
    with pytest.raises(ValueError, match=r"does not match the world.s dt 0\.1 s"):
        r.act(obs)


def test_an_old_robot_file_with_control_period_names_the_key(tmp_path):
    # issue 26: the tick is the world's (world.dt); an old robot.yaml says where it went
    from swarm_contracts.configio import ConfigError, load

    old = tmp_path / "robot.yaml"
    old.write_text("foraging:\n  control_period: 0.1\n  cruise_speed: 0.1\n")
    with pytest.raises(ConfigError) as caught:
        load(RobotConfig, old)
    message = str(caught.value)
    assert f"{old}: foraging: control_period is no longer a robot setting" in message
    assert "world.dt" in message
    with pytest.raises(ConfigError, match=r"foraging\.control_period"):
        with_overrides(RobotConfig(), {"foraging.control_period": 0.1})


def test_a_fixed_point_robot_refuses_a_tick_of_no_whole_ms():
    config = with_overrides(RobotConfig(), {"ucb.arithmetic": "fixed"})
    with pytest.raises(ValueError, match=r"whole number of ms, got world\.dt = 0\.1005 s"):
        RobotBatch(config, GEOMETRY, [2], [0], dt=0.1005)
    told = RobotBatch(config, GEOMETRY, [2], [0], dt=None)
    with pytest.raises(ValueError, match="whole number of ms"):
        told.dt = 0.1005
    told.dt = 0.05
    assert told.method.fixed.dt_ms == 50
