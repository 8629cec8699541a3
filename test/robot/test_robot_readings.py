"""The robot-side readings of the paper (issue 11): each setting's behaviour on scripted sensors.

- ``avoidance.end``: an action ends after ``action_time`` or once the robot is clear;
- ``avoidance.collision_ends``: C ends when the robot is clear, or when it forages again;
- ``council.clear_vote``: a clear learner votes for its sensor's direction or the heading;
- ``ucb.bonus_scale``: the UCB1 bonus scaled by the range or by twice the running std.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_robot_stages import blocked_during, run

from swarm_rl.learners.ct_ucb1 import CTUCB1
from swarm_rl.testing import clear_observation


def test_action_that_ends_once_clear_lets_the_next_stage_begin_at_once():
    script = blocked_during(range(10, 13), 0)  # stage 0 at 10, clear at 13
    script.update(blocked_during(range(20, 31), 2))  # blocked again at 20
    _, timed = run(script, 60, **{"avoidance.end": "time"})
    _, clear = run(script, 60, **{"avoidance.end": "clear"})
    assert [r.tick for r in timed] == [10, 25]  # waits for the 1.5 s action
    assert [r.tick for r in clear] == [10, 20]  # the action ended at tick 13
    assert clear[1].previous_collision_time == pytest.approx(0.3)
    assert clear[1].previous_productive_time == pytest.approx(0.7)


def test_action_that_ends_once_clear_is_capped_by_the_action_time():
    _, d = run(blocked_during(range(10, 50), 0, 1), 50, **{"avoidance.end": "clear"})
    assert [r.tick for r in d] == [10, 25, 40]


def test_leds_show_avoiding_only_while_the_action_runs():
    robot, _ = run(blocked_during(range(10, 13), 0), 14, **{"avoidance.end": "clear"})
    command = robot.act(clear_observation(1, 14))
    assert command.led.tolist() == [1]  # searching again, not avoiding


def test_collision_time_counts_the_whole_manoeuvre_when_it_ends_at_foraging():
    script = blocked_during(range(10, 13), 0)  # clear at 13, the action runs to 25
    script.update(blocked_during([40], 0))
    timed = {"avoidance.end": "time"}
    _, clear = run(script, 50, **timed, **{"avoidance.collision_ends": "clear"})
    _, foraging = run(script, 50, **timed, **{"avoidance.collision_ends": "foraging"})
    assert clear[1].previous_collision_time == pytest.approx(0.3)
    assert clear[1].previous_productive_time == pytest.approx(2.7)
    assert foraging[1].previous_collision_time == pytest.approx(1.5)  # 10 -> 25
    assert foraging[1].previous_productive_time == pytest.approx(1.5)  # 25 -> 40


def test_collision_ends_foraging_with_end_clear_equals_end_clear():
    script = blocked_during(range(10, 13), 0)
    script.update(blocked_during([40], 0))
    _, a = run(script, 50, **{"avoidance.end": "clear", "avoidance.collision_ends": "clear"})
    _, b = run(script, 50, **{"avoidance.end": "clear", "avoidance.collision_ends": "foraging"})
    assert [(r.tick, r.previous_collision_time) for r in a[1:]] == [
        (r.tick, r.previous_collision_time) for r in b[1:]
    ]


@pytest.mark.parametrize(
    ("reading", "expected"), [("sector", [0, 1, 2, 3, 4, 5, 6, 7]), ("heading", [0] * 8)]
)
def test_clear_learners_vote_for_their_sector_or_for_the_heading(reading, expected):
    _, d = run({10: [(3, 0.0)]}, 11, **{"council.clear_vote": reading})
    votes = list(d[0].votes)
    clear = [v for i, v in enumerate(votes) if i != 3]
    assert clear == [e for i, e in enumerate(expected) if i != 3]


def test_heading_vote_makes_keeping_on_the_most_likely_action():
    # one blocked sensor among eight: seven votes say "keep going"
    _, d = run({10: [(4, 0.0)]}, 11, **{"council.clear_vote": "heading"})
    assert int(np.argmax(d[0].distribution)) == 0
    assert d[0].distribution[0] >= 7 / 8 - 1e-9


def _ucb(scale: str) -> CTUCB1:
    return CTUCB1(1, 1, 1, 2, rate=0.1, exploration=1.0, bonus_scale=scale)


def test_std_bonus_scale_is_twice_the_running_standard_deviation():
    rng = np.random.default_rng(4)
    samples = rng.normal(0.2, 0.3, size=200)
    samples[17] = -40.0  # one rare outlier (a long chained stage)
    learner = _ucb("std")
    for k, x in enumerate(samples):
        learner.update(np.array([0]), np.array([[0]]), np.array([[k % 2]]), np.array([x]))
    assert learner._scale(np.array([0]))[0] == pytest.approx(2.0 * samples.std())
    ranged = _ucb("range")
    for k, x in enumerate(samples):
        ranged.update(np.array([0]), np.array([[0]]), np.array([[k % 2]]), np.array([x]))
    assert ranged._scale(np.array([0]))[0] == pytest.approx(samples.max() - samples.min())
    # the outlier sets the range for good; the std it moves far less
    assert ranged._scale(np.array([0]))[0] > 5 * learner._scale(np.array([0]))[0]


def test_std_bonus_scale_is_saved_with_the_tables():
    assert "rate_stats" in _ucb("std").arrays()
    assert "rate_stats" not in _ucb("range").arrays()
    shapes = CTUCB1.table_shapes(1, 8, 2, 8, "std")
    assert shapes["rate_stats"][0] == (1, 3)


def test_unknown_bonus_scale_is_refused():
    with pytest.raises(ValueError, match="bonus_scale"):
        _ucb("minmax")
