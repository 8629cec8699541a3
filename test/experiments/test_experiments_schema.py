"""The experiment file: strict loading, errors naming the key; the sweep's expansion."""

from __future__ import annotations

from pathlib import Path

import pytest

from swarm_contracts.configio import ConfigError, with_overrides
from swarm_harness.experiments.schema import load_experiment
from swarm_harness.experiments.sweep import expand, lines_of, make_tasks

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "config" / "experiments" / "paper.yaml"
QUICK = ROOT / "config" / "experiments" / "quick.yaml"

GOOD = """
name: tiny
sweep: {arenas: [arena1], robots: [4], seeds: {first: 0, count: 2}}
protocol: {learning_hours: 0.01, evaluation_minutes: 1.0, curve_window_minutes: 0.2}
comparisons:
  - {name: methods, methods: [modular, random]}
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "experiment.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("text", "key"),
    [
        (GOOD.replace("count: 2", "cuont: 2"), "sweep.seeds.cuont"),
        (GOOD.replace("count: 2", "count: 0"), "sweep.seeds.count"),
        (GOOD.replace("count: 2", 'count: "2"'), "sweep.seeds.count"),
        (GOOD.replace("learning_hours: 0.01", "learning_hours: -1"), "protocol.learning_hours"),
        (GOOD.replace("robots: [4]", "robots: [4, 4]"), "sweep.robots"),
        (GOOD.replace("arenas: [arena1]", "arenas: [arena9]"), "sweep.arenas.0"),
        (GOOD.replace("modular, random", "modular, ramdon"), "comparisons.0.methods.1"),
        (GOOD.replace("name: tiny", "name: Tiny Sweep"), "name"),
        (GOOD + "extra: 1\n", "extra"),
    ],
)
def test_malformed_file_is_an_error_naming_the_key(tmp_path: Path, text: str, key: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as error:
        load_experiment(path)
    message = str(error.value)
    assert str(path) in message
    assert f"{key}:" in message


def test_modular_with_algorithmic_actions_is_rejected(tmp_path: Path) -> None:
    text = GOOD.replace("[modular, random]}", "[modular], actions: [algorithmic]}")
    with pytest.raises(ConfigError, match=r"comparisons\.0\.actions"):
        load_experiment(write(tmp_path, text))


def test_paper_file_is_the_full_protocol() -> None:
    paper = load_experiment(PAPER)
    assert paper.sweep.robots == tuple(range(4, 37, 4))
    assert paper.sweep.seeds.count == 20
    assert paper.sweep.arenas == ("arena1", "arena2", "arena3")
    assert paper.protocol.learning_hours == 12.0
    assert paper.protocol.evaluation_minutes == 20.0
    runs = expand(paper)
    learning = [run for run in runs if run.learns]
    # 7 learning configurations (modular delta with sigma in degrees and in steps,
    # R-learning delta, CT Q-learning, modular omega, R-learning omega, R-learning
    # with algorithmic actions) x 3 arenas x 9 robot counts x 20 seeds.
    assert len(learning) == 7 * 3 * 9 * 20
    assert len(runs) - len(learning) == 2 * 3 * 9 * 20
    steps = sum(run.robot_steps for run in learning)
    assert 30e9 < steps < 36e9  # three evaluation arms per learning run


def test_run_ids_are_stable_and_independent_of_order(tmp_path: Path) -> None:
    one = load_experiment(write(tmp_path, GOOD))
    swapped = with_overrides(
        one,
        {"comparisons": [{"name": "methods", "methods": ["random", "modular"]}]},
    )
    ids = sorted(run.run_id for run in expand(one))
    assert ids == sorted(run.run_id for run in expand(swapped))
    assert len(set(ids)) == len(ids) == 4
    # A known id pins the hash against accidental changes (which would make every
    # committed result look unfinished).
    random_seed0 = next(r for r in expand(one) if r.method == "random" and r.seed == 0)
    assert random_seed0.learning_hours == 0.01 and random_seed0.reward == "none"
    modular_seed0 = next(r for r in expand(one) if r.method == "modular" and r.seed == 0)
    assert random_seed0.run_id == "6f2750e3dea37d5d"  # changed with the warm-up
    assert modular_seed0.run_id == "9733cef951ad5ede"  # unchanged since the first sweeps
    more = with_overrides(one, {"sweep.seeds.count": 3})
    assert set(ids) < {run.run_id for run in expand(more)}
    longer = with_overrides(one, {"protocol.learning_hours": 0.02})
    changed = {run.run_id for run in expand(longer)} - set(ids)
    assert len(changed) == 4  # random warms up as long as modular learns


def test_shared_runs_are_run_once_and_tasks_batch_seeds() -> None:
    quick = load_experiment(QUICK)
    runs = expand(quick)
    assert len({run.run_id for run in runs}) == len(runs)
    lines = {c.name: lines_of(quick, c) for c in quick.comparisons}
    assert {(line.method, line.reward) for line in lines["rewards"]} == {
        ("modular", "delta"),
        ("modular", "omega"),
        ("r_learning", "delta"),
        ("r_learning", "omega"),
    }
    assert [line.actions for line in lines["actions"]] == ["vectorial", "algorithmic"]
    tasks = make_tasks(runs, rows_per_batch=24)
    assert sorted(r.run_id for t in tasks for r in t.runs) == sorted(r.run_id for r in runs)
    for task in tasks:
        keys = {run.batch_key for run in task.runs}
        assert len(keys) == 1 and len(task.runs) <= max(1, 24 // task.runs[0].robots)
    # 20 seeds of 28 robots in batches of at most 360 // 28 = 12 worlds: 2 x 10.
    paper = load_experiment(PAPER)
    group = [r for r in expand(paper) if r.robots == 28 and r.method == "random"]
    group = [r for r in group if r.arena == "arena1"]
    assert sorted(len(t.runs) for t in make_tasks(group, 360)) == [10, 10]


@pytest.mark.parametrize(
    "path", sorted((ROOT / "config" / "experiments").glob("*.yaml")), ids=lambda p: p.name
)
def test_every_shipped_experiment_file_loads(path: Path) -> None:
    experiment = load_experiment(path)
    assert experiment.name == path.stem
    assert expand(experiment)


READINGS = (
    GOOD
    + """
readings:
  - {name: default}
  - name: heading
    label: clear learners vote the heading
    robot: {council.sigma: 3.0}
    applies_to: [modular]
  - name: bigger
    world: {pucks.count: 25}
"""
)


def test_default_reading_is_one_named_default(tmp_path: Path) -> None:
    experiment = load_experiment(write(tmp_path, GOOD))
    assert [r.name for r in experiment.readings] == ["default"]
    assert experiment.reading().world == {} and experiment.reading().applies("random")
    assert {run.reading for run in expand(experiment)} == {"default"}


def test_readings_apply_only_to_their_methods_and_share_runs(tmp_path: Path) -> None:
    experiment = load_experiment(write(tmp_path, READINGS))
    runs = expand(experiment)
    # default: 2 methods x 2 seeds; heading: modular only (random shares the
    # default's runs); bigger: both methods again.
    assert len(runs) == 4 + 2 + 4
    by_reading = {name: [r for r in runs if r.reading == name] for name in ("default", "heading")}
    assert {r.method for r in by_reading["heading"]} == {"modular"}
    assert all(dict(r.robot) == {"council.sigma": 3.0} for r in by_reading["heading"])
    assert all(r.robot == () for r in by_reading["default"])
    only = expand(experiment, ["heading"])
    assert {r.method for r in only} == {"modular", "random"}
    random_runs = {r.run_id for r in only if r.method == "random"}
    assert random_runs == {r.run_id for r in by_reading["default"] if r.method == "random"}
    bigger = [r for r in runs if r.reading == "bigger"]
    assert all(dict(r.world) == {"pucks.count": 25} for r in bigger)
    with pytest.raises(ConfigError, match="no reading 'nope'"):
        expand(experiment, ["nope"])


def test_repeated_reading_names_are_an_error(tmp_path: Path) -> None:
    text = GOOD + "readings: [{name: a}, {name: a}]\n"
    with pytest.raises(ConfigError, match="readings: repeated names"):
        load_experiment(write(tmp_path, text))


def test_a_bad_override_key_fails_before_anything_runs(tmp_path: Path) -> None:
    from swarm_harness.experiments.runner import run_sweep

    text = GOOD + "readings: [{name: default}, {name: typo, robot: {council.sigmaa: 1}}]\n"
    experiment = load_experiment(write(tmp_path, text))  # the schema does not check keys
    out = tmp_path / "out"
    with pytest.raises(ConfigError, match=r"council\.sigmaa"):
        run_sweep(experiment, out, workers=1, show_progress=False)
    assert not out.exists()


def test_methods_a_reading_skips_run_the_reference_readings_runs(tmp_path: Path) -> None:
    text = GOOD + (
        "readings:\n  - {name: base, world: {pucks.count: 30}}\n"
        "  - {name: only_modular, robot: {council.sigma: 3.0}, applies_to: [modular]}\n"
    )
    runs = expand(load_experiment(write(tmp_path, text)))
    assert len(runs) == 4 + 2  # random under only_modular is base's run
    randoms = [r for r in runs if r.method == "random"]
    assert {r.reading for r in randoms} == {"base"}
    assert all(dict(r.world) == {"pucks.count": 30} for r in randoms)
    modular = [r for r in runs if r.reading == "only_modular"]
    assert all(r.world == () and dict(r.robot) == {"council.sigma": 3.0} for r in modular)


def test_a_reading_with_a_base_extends_it_and_shares_its_runs(tmp_path: Path) -> None:
    text = GOOD + (
        "readings:\n  - {name: default}\n"
        "  - {name: before, world: {pucks.count: 30}, robot: {council.sigma: 3.0}}\n"
        "  - {name: vote, base: before, robot: {council.credit: executed},"
        " applies_to: [modular]}\n"
    )
    runs = expand(load_experiment(write(tmp_path, text)))
    assert len(runs) == 4 + 4 + 2  # random under 'vote' is the base's run, not default's
    vote = [r for r in runs if r.reading == "vote"]
    assert {r.method for r in vote} == {"modular"}
    assert all(dict(r.world) == {"pucks.count": 30} for r in vote)
    assert all(dict(r.robot) == {"council.sigma": 3.0, "council.credit": "executed"} for r in vote)
    only = expand(load_experiment(write(tmp_path, text)), ["vote"])
    assert {r.reading for r in only if r.method == "random"} == {"before"}


def test_a_base_must_be_listed_before_the_reading(tmp_path: Path) -> None:
    text = GOOD + "readings: [{name: a, base: b}, {name: b}]\n"
    with pytest.raises(ConfigError, match="base 'b' is not a reading listed before it"):
        load_experiment(write(tmp_path, text))
