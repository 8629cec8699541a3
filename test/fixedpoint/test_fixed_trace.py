"""The fixed mode's decisions in a real run replay identically through the scalar reference.

A trace (`swarm_harness.firmware.trace.record`) holds every stage's inputs and
the batched mode's action and votes; `reference.replay` recomputes them one
robot at a time in plain Python ints, from the spec's rules (issue 16).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from sim_world import WorldBatch, load_world_config
from swarm_harness.firmware import trace
from swarm_rl.fixedpoint import reference
from swarm_rl.robot import ArenaGeometry, RobotBatch
from swarm_rl.testing import DT, select_rows


def _expected(records: list[str]) -> list[tuple[int, list[int]]]:
    out = []
    for record in records:
        if record.startswith("D "):
            fields = [int(v) for v in record.split()[1:]]
            out.append((fields[10], fields[11:19]))
    return out


def _check(records: list[str]) -> int:
    records = [r for r in records if not r.startswith("#")]
    want = _expected(records)
    got = [(action, list(votes)) for action, votes in reference.replay(records)]
    for k, (g, w) in enumerate(zip(got, want, strict=True)):
        assert g == w, f"D record {k}: reference {g}, batched {w}"
    return len(want)


@pytest.mark.parametrize(
    "readings",
    [
        {"council.clear_vote": "sector", "council.sigma_unit": "deg", "ucb.bonus_scale": "std"},
        {
            "council.clear_vote": "heading",
            "council.sigma_unit": "step",
            "ucb.bonus_scale": "range",
        },
    ],
    ids=["sector-deg-std", "heading-step-range"],
)
def test_a_short_batched_run_replays_through_the_reference(readings):
    records = trace.record(
        robots=12, seeds=(0, 1), ticks=400, learning_ticks=300, overrides=readings
    )
    decisions = _check(records)
    assert decisions > 300
    learning = {r.split()[1] for r in records if r.startswith("D ")}
    assert learning == {"0", "1"}  # learning and greedy decisions both covered


@pytest.mark.parametrize(
    "settings",
    [
        {"reward.kind": "omega", "council.credit": "executed"},
        {"reward.kind": "ei", "ucb.bonus_scale": "range"},
        {"method.state": "extended", "council.sigma_unit": "step"},
        {"ucb.exploration": 0.37, "ucb.rate": 0.25, "reward.alpha": 0.6, "reward.beta": 1.7},
    ],
    ids=["omega-executed", "ei-range", "extended-step", "other-constants"],
)
def test_the_other_rewards_credits_and_constants_replay_too(settings):
    records = trace.record(
        robots=12, seeds=(4,), ticks=400, learning_ticks=300, overrides=settings
    )
    assert _check(records) > 150


READINGS = list(itertools.product(("sector", "heading"), ("deg", "step"), ("std", "range")))


@pytest.mark.slow
@pytest.mark.parametrize("clear_vote, sigma_unit, bonus_scale", READINGS)
def test_ten_thousand_stages_of_a_36_robot_sweep_replay_identically(
    clear_vote, sigma_unit, bonus_scale
):
    overrides = {
        "council.clear_vote": clear_vote,
        "council.sigma_unit": sigma_unit,
        "ucb.bonus_scale": bonus_scale,
    }
    records = trace.record(robots=36, seeds=(0, 1), ticks=2600, overrides=overrides)
    assert _check(records) >= 10_000


def test_the_trace_file_round_trips(tmp_path):
    records = trace.record(robots=4, seeds=(3,), ticks=200)
    path = trace.write(tmp_path / "t.txt", records)
    assert trace.read(path) == [r for r in records if not r.startswith("#")]
    assert records[2].startswith("C 2 6554 65536 65536 65536 0 1 0 0 65536 0 0 0 0")


def _two_worlds(overrides: dict, seeds: list[int]):
    """Fixed-mode robot settings, arena 1's geometry, 2 worlds of 12 robots reset to `seeds`."""
    world_config = load_world_config(arena="arena1")
    world = WorldBatch(world_config, 12, 2)
    obs, _ = world.reset(seeds=seeds)
    geometry = ArenaGeometry.from_arena(world_config.arena)
    return trace.fixed_config(overrides), geometry, world, obs  # world.config.dt: the tick


def test_one_robot_alone_decides_as_in_the_batch_in_a_world():
    """Fixed mode: a robot fed its own observations is its row of a 2-world batch."""
    config, geometry, world, obs = _two_worlds({"council.sigma_unit": "step"}, [5, 6])
    batch = RobotBatch.for_worlds(config, geometry, [5, 6], 12, dt=world.config.dt)
    rows = (3, 19)
    alone = {
        row: RobotBatch(config, geometry, [5 + row // 12], [row % 12], dt=world.config.dt)
        for row in rows
    }
    decided = 0
    for tick in range(500):
        batch.learning = alone[3].learning = alone[19].learning = tick < 400
        command = batch.act(obs)
        for row, robot in alone.items():
            single = robot.act(select_rows(obs, [row]))
            assert single.angular[0] == command.angular[row], (row, tick)
            if robot.decisions is not None:
                decided += 1
                mine = batch.decisions.rows.tolist().index(row)
                assert robot.decisions.action[0] == batch.decisions.action[mine]
                assert np.array_equal(robot.decisions.votes[0], batch.decisions.votes[mine])
        obs, _ = world.step(command)
    assert decided > 20
    for row, robot in alone.items():
        for name, array in robot.learner_arrays().items():
            assert np.array_equal(array[0], batch.learner_arrays()[name][row]), name


def test_save_and_resume_mid_run_is_the_uninterrupted_run(tmp_path):
    """Fixed mode in a world: save at tick 260 (PCG32 state included), resume, same future."""
    config, geometry, world, obs = _two_worlds({"ucb.bonus_scale": "range"}, [7, 8])
    straight = RobotBatch.for_worlds(config, geometry, [7, 8], 12, dt=world.config.dt)
    observations = []
    for _ in range(520):
        observations.append(obs)
        obs, _ = world.step(straight.act(obs))
        if len(observations) == 260:
            straight.save(tmp_path / "mid.npz")
            saved_tables = {k: v.copy() for k, v in straight.learner_arrays().items()}
    resumed = RobotBatch.for_worlds(config, geometry, [7, 8], 12, dt=world.config.dt)
    resumed.load(tmp_path / "mid.npz")
    for name, array in resumed.learner_arrays().items():
        assert np.array_equal(array, saved_tables[name]), name
    replay = RobotBatch.for_worlds(config, geometry, [7, 8], 12, dt=world.config.dt)
    for o in observations[:260]:
        replay.act(o)
    decided = 0
    for o in observations[260:]:
        a, b = resumed.act(o), replay.act(o)
        assert np.array_equal(a.angular, b.angular) and np.array_equal(a.linear, b.linear)
        decided += 0 if replay.decisions is None else len(replay.decisions)
    assert decided > 50
    for name, array in straight.learner_arrays().items():
        assert np.array_equal(array, resumed.learner_arrays()[name]), name


def test_a_policy_only_load_keeps_each_robots_own_generator(tmp_path):
    config = trace.fixed_config()
    geometry = ArenaGeometry(1.2247, [[0.61, 0.61]], [0.15])
    trained = RobotBatch.for_worlds(config, geometry, [4], 6, dt=DT)
    trained.learner_arrays()["values"][:] = 7  # stand-in for a learned policy
    trained.learner_arrays()["pcg_state"][:] = 12345
    trained.save(tmp_path / "policy.npz")
    robot = RobotBatch(config, geometry, [9], [2], dt=DT)
    own = {k: robot.learner_arrays()[k].copy() for k in ("pcg_state", "pcg_inc")}
    robot.load(tmp_path / "policy.npz", policy_only=True, rows=[3])
    assert (robot.learner_arrays()["values"] == 7).all()
    for name, array in own.items():
        assert np.array_equal(robot.learner_arrays()[name], array), name
