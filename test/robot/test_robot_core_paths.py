"""The compiled robot core (issue 15) against the numpy reference: the same bits, every reading.

`RobotBatch(core="compiled")` runs the tick in one numba pass
(`swarm_rl.kernels`; for the fixed-point modular method
`swarm_rl.fixedpoint.kernels`); `core="python"` the numpy code. Over a few hundred
ticks of a real world (learning, then greedy), both must give the same
commands, the same decisions (every field, dtype and shape), the same learner
tables and stage counters, and the same saved state.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from swarm_contracts import fmath
from swarm_contracts.configio import with_overrides
from swarm_rl import kernels
from swarm_rl.config import RobotConfig
from swarm_rl.robot import ArenaGeometry, RobotBatch
from swarm_rl.testing import DT

TICKS = 300

# every reading the compiled path covers, each toggled from the defaults, and some together
READINGS = [
    {},
    {"method.state": "extended"},
    {"ucb.bonus_scale": "range"},
    {"council.sigma_unit": "step"},
    {"council.credit": "executed"},
    {"council.clear_vote": "heading"},
    {"reward.kind": "omega"},
    {"reward.kind": "ei"},
    {"avoidance.end": "time", "avoidance.collision_ends": "clear"},
    {
        "method.state": "extended",
        "council.sigma_unit": "step",
        "council.clear_vote": "heading",
        "ucb.bonus_scale": "range",
        "reward.kind": "ei",
    },
    {"reward.alpha": 0.5, "reward.beta": 2.0, "ucb.exploration": 0.3, "ucb.rate": 0.25},
    {"method.name": "random"},
    {"method.name": "dynamic_window"},
    {"method.name": "dynamic_window", "avoidance.dynamic_window_clearance": 0.03},
]
# the fixed-point modular method (its own kernel, swarm_rl.fixedpoint.kernels) under the
# same readings, and a quantised setting that rounds (rate 0.3 is not a multiple of 2^-16)
FIXED = [
    {"ucb.arithmetic": "fixed", **reading}
    for reading in READINGS
    if reading.get("method.name", "modular") == "modular"
] + [{"ucb.arithmetic": "fixed", "ucb.rate": 0.3, "ucb.exploration": 1.7, "reward.alpha": 0.7}]
# the methods whose stages stay in numpy between two compiled passes (core "hybrid")
HYBRID = [
    {"method.name": "r_learning"},
    {"method.name": "q_learning_ct", "reward.kind": "omega"},
    {"method.name": "r_learning_algorithmic"},
    # the readings beyond the paper: the one-pass kernels do not implement them
    {"reward.kind": "progress"},
    {"council.blocked_weight": "confidence"},
    {"method.state": "kind", "council.clear_vote": "heading"},
]


def _config(overrides: dict) -> RobotConfig:
    return with_overrides(RobotConfig(), overrides, "test") if overrides else RobotConfig()


def _same(a: object, b: object, what: str) -> None:
    if isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray), what
        assert (a.dtype, a.shape) == (b.dtype, b.shape), what
        assert np.ascontiguousarray(a).tobytes() == np.ascontiguousarray(b).tobytes(), what
    else:
        assert a == b or (a is None and b is None), what


def _same_tick(python: RobotBatch, compiled: RobotBatch, cp, cc, tick: int) -> None:
    for field in ("linear", "angular", "led"):
        _same(getattr(cp, field), getattr(cc, field), f"tick {tick}: command {field}")
    dp, dc = python.decisions, compiled.decisions
    assert (dp is None) == (dc is None), f"tick {tick}: decisions"
    if dp is not None:
        for field in dataclasses.fields(dp):
            name = field.name
            _same(getattr(dp, name), getattr(dc, name), f"tick {tick}: decisions.{name}")


def _same_state(python: RobotBatch, compiled: RobotBatch) -> None:
    for name, table in python.learner_arrays().items():
        _same(table, compiled.learner_arrays()[name], f"learner {name}")
    for name, array in python.runtime.items():
        _same(array, compiled.runtime[name], f"runtime {name}")
    counters_p, counters_c = python.counters(), compiled.counters()
    for field in dataclasses.fields(counters_p):
        _same(getattr(counters_p, field.name), getattr(counters_c, field.name), field.name)


def _run(
    overrides: dict, arena: str = "arena1", robots: int = 16, worlds: int = 2, core="compiled"
) -> int:
    """Both paths side by side on one world batch; returns the stages begun."""
    from sim_world import WorldBatch, load_world_config

    world_config = load_world_config(arena=arena)
    geometry = ArenaGeometry.from_arena(world_config.arena)
    config = _config(overrides)
    seeds = list(range(3, 3 + worlds))
    world = WorldBatch(world_config, robots, worlds)
    obs, _ = world.reset(seeds=seeds)
    python = RobotBatch.for_worlds(
        config, geometry, seeds, robots, core="python", dt=world_config.dt
    )
    compiled = RobotBatch.for_worlds(
        config, geometry, seeds, robots, core="compiled", dt=world_config.dt
    )
    assert (python.core, compiled.core) == ("python", core)
    for tick in range(TICKS):
        if tick == TICKS // 2:
            python.learning = compiled.learning = False
        cp, cc = python.act(obs), compiled.act(obs)
        _same_tick(python, compiled, cp, cc, tick)
        obs, _ = world.step(cp)
    _same_state(python, compiled)
    return int(compiled.counters().stages.sum())


@pytest.mark.parametrize("overrides", READINGS, ids=lambda o: ",".join(map(str, o.values())))
def test_compiled_and_python_paths_agree(overrides: dict) -> None:
    assert _run(overrides) > 50  # enough stages to exercise close, learn and decide


@pytest.mark.parametrize("overrides", FIXED, ids=lambda o: ",".join(map(str, o.values())))
def test_fixed_point_compiled_and_python_paths_agree(overrides: dict) -> None:
    assert _run(overrides) > 50


@pytest.mark.parametrize("overrides", HYBRID, ids=lambda o: ",".join(map(str, o.values())))
def test_hybrid_and_python_paths_agree(overrides: dict) -> None:
    assert _run(overrides, core="hybrid") > 50


def test_two_bases_and_a_robot_alone_agree() -> None:
    _run({}, arena="arena3", robots=24, worlds=1)
    _run({"method.state": "extended"}, arena="arena2", robots=1, worlds=1)
    _run({"ucb.arithmetic": "fixed"}, arena="arena3", robots=24, worlds=1)
    _run({"ucb.arithmetic": "fixed"}, arena="arena2", robots=1, worlds=1)
    _run({"method.name": "r_learning_algorithmic"}, "arena3", robots=24, worlds=1, core="hybrid")


@pytest.mark.parametrize("overrides", [{}, {"ucb.arithmetic": "fixed"}], ids=("float", "fixed"))
def test_a_run_resumes_across_the_paths(tmp_path, overrides: dict) -> None:
    """Saved by one path, loaded and continued by the other: the same as one path throughout."""
    from sim_world import WorldBatch, load_world_config

    world_config = load_world_config(arena="arena1")
    geometry = ArenaGeometry.from_arena(world_config.arena)
    world = WorldBatch(world_config, 12, 1)
    obs, _ = world.reset(seeds=[8])
    config, dt = _config(overrides), world_config.dt
    first = RobotBatch.for_worlds(config, geometry, [8], 12, core="compiled", dt=dt)
    reference = RobotBatch.for_worlds(config, geometry, [8], 12, core="python", dt=dt)
    for _ in range(150):
        command = first.act(obs)
        reference.act(obs)
        obs, _ = world.step(command)
    first.save(tmp_path / "state.npz")
    resumed = RobotBatch.for_worlds(config, geometry, [8], 12, core="python", dt=dt)
    resumed.load(tmp_path / "state.npz")
    for tick in range(150):
        cr, cp = reference.act(obs), resumed.act(obs)
        _same_tick(reference, resumed, cr, cp, tick)
        obs, _ = world.step(cr)
    _same_state(reference, resumed)


def test_the_core_keyword() -> None:
    geometry = ArenaGeometry(1.2247, [[0.61, 0.61]], [0.15])
    for overrides, compiled in (
        ({}, "compiled"),
        ({"ucb.arithmetic": "fixed"}, "compiled"),
        ({"method.name": "r_learning"}, "hybrid"),
    ):
        config = _config(overrides)
        assert RobotBatch(config, geometry, [1], [0], dt=DT).core == compiled
        assert RobotBatch(config, geometry, [1], [0], core="compiled", dt=DT).core == compiled
        assert RobotBatch(config, geometry, [1], [0], core="python", dt=DT).core == "python"
    with pytest.raises(ValueError, match="core must be one of"):
        RobotBatch(RobotConfig(), geometry, [1], [0], core="numba", dt=DT)


def test_scalar_atan2_and_log_are_fmaths_bits() -> None:
    rng = np.random.default_rng(11)
    y, x = rng.normal(size=(2, 20_000)) * rng.choice([1e-3, 1.0, 1e3], size=(2, 20_000))
    special = np.array([0.0, -0.0, 1.0, -1.0, 2.0, -2.0])
    y = np.concatenate([y, np.repeat(special, 6)])
    x = np.concatenate([x, np.tile(special, 6)])
    compiled = np.array([kernels.atan2(a, b) for a, b in zip(y, x, strict=True)])
    assert compiled.tobytes() == fmath.atan2(y, x).tobytes()
    counts = np.concatenate([np.arange(1.0, 5000.0), rng.uniform(0.1, 1e9, 5000)])
    compiled = np.array([kernels.log(c) for c in counts])
    assert compiled.tobytes() == fmath.log(counts).tobytes()


def test_compiled_fixed_point_functions_are_the_specs() -> None:
    """ln_q, sqrt_q (also where x << 16 wraps 64 bits) and PCG32's draws, to the bit."""
    from swarm_rl.fixedpoint import arith, pcg32
    from swarm_rl.fixedpoint import kernels as fixed

    rng = np.random.default_rng(5)
    n = np.concatenate([np.arange(1, 5000), rng.integers(1, 2**32, 5000)])
    assert [fixed.ln_q(int(v)) for v in n] == arith.ln_q(n).tolist()
    x = np.concatenate(
        [
            np.arange(0, 3000),
            rng.integers(0, 2**62, 3000),
            2 ** np.arange(62) - 1,
            2 ** np.arange(62),
        ]
    )
    assert [fixed.sqrt_q(int(v)) for v in x] == arith.sqrt_q(x).tolist()
    state, inc = pcg32.srandom(rng.integers(0, 2**63, 50, dtype=np.uint64), np.arange(50))
    plain, compiled = state.copy(), state.copy()
    rows = np.arange(50)
    for _ in range(3):
        expected = pcg32.draw(plain, inc, rows, 2)
        got = [fixed.draw2(compiled, inc, b) for b in rows]
        assert got == [tuple(r) for r in expected.tolist()]
        assert compiled.tobytes() == plain.tobytes()


def test_the_compiled_path_checks_observations_as_the_python_path() -> None:
    from swarm_rl.testing import scripted_observation

    geometry = ArenaGeometry(1.2247, [[0.61, 0.61]], [0.15])
    for core in ("python", "compiled"):
        robots = RobotBatch(RobotConfig(), geometry, [1, 1], [0, 1], core=core, dt=DT)
        with pytest.raises(ValueError, match=r"must be \(2, 8\)"):
            robots.act(scripted_observation(0, 3))
        wrong_time = scripted_observation(4, 2)
        wrong_time.time = 0.7
        with pytest.raises(ValueError, match="does not match the world's dt"):
            robots.act(wrong_time)


def test_compiled_draws_are_numpys() -> None:
    """swarm_rl.draws.fill: SeedSequence, PCG64 and random of numpy, to the bit."""
    from swarm_rl.rng import BLOCK_TICKS, RobotStreams

    seeds = np.array([0, 5, 2**40 + 3, 2**62 + 17, 123456789, 7])
    ids = np.array([0, 3, 35, 719, 5, 2**33])
    plain, compiled = RobotStreams(seeds, ids), RobotStreams(seeds, ids)
    compiled.use_compiled()
    assert compiled._compiled is not None
    for ticks in (0, 3, BLOCK_TICKS - 1, BLOCK_TICKS, 5 * BLOCK_TICKS + 9):
        plain.seek(ticks)
        compiled.seek(ticks)
        assert plain.next().tobytes() == compiled.next().tobytes()


def test_a_method_replaced_after_construction_is_the_one_that_runs() -> None:
    """swarm_harness.envs.stage sets its own method on a random-method batch: it must decide."""
    from swarm_rl.methods import RandomMethod
    from swarm_rl.testing import scripted_observation

    class Ahead(RandomMethod):
        def decide(self, stage, learning):
            choice = super().decide(stage, learning)
            choice.action[:] = 0
            choice.heading[:] = 0.0
            return choice

    geometry = ArenaGeometry(1.2247, [[0.61, 0.61]], [0.15])
    config = _config({"method.name": "random"})
    robots = RobotBatch(config, geometry, [1] * 6, np.arange(6), dt=DT)
    assert robots.core == "compiled"
    robots.method = Ahead(config, 6)
    actions = []
    for tick in range(60):
        robots.act(scripted_observation(tick, 6))
        if robots.decisions is not None:
            actions += list(robots.decisions.action)
    assert robots.core == "hybrid" and actions and set(actions) == {0}
