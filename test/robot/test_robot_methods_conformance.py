"""Every registered method conforms; a method registers from outside the package."""

from __future__ import annotations

import importlib.metadata
import re
from pathlib import Path

import pytest
import yaml

from swarm_contracts.configio import ConfigError, from_mapping, load, with_overrides
from swarm_harness.experiments.schema import Experiment
from swarm_rl import conformance, registry
from swarm_rl.config import RobotConfig, default_config_path
from swarm_rl.robot import RobotBatch
from swarm_rl.testing import DT

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = "blind_bandit"


@pytest.mark.parametrize("check", conformance.CHECKS, ids=lambda c: c.__name__)
@pytest.mark.parametrize("name", registry.names())
def test_every_registered_method_conforms(name, check):
    check(name)


@pytest.mark.parametrize("name", registry.names())
def test_every_registered_method_saves_and_loads(name, tmp_path):
    conformance.check_save_load(name, tmp_path)


def test_the_builtins_are_registered_in_order():
    assert registry.names() == (
        "random",
        "dynamic_window",
        "modular",
        "r_learning",
        "q_learning_ct",
        "r_learning_algorithmic",
    )
    assert registry.learning_names() == registry.names()[2:]
    assert list(registry.sections()) == ["ucb", "council", "r_learning", "q_learning_ct"]


def test_an_unknown_method_is_an_error_listing_the_known_ones():
    with pytest.raises(ConfigError, match=r"method\.name: .*unknown method 'modulr'.*modular"):
        with_overrides(RobotConfig(), {"method.name": "modulr"}, "robot.yaml")
    comparison = {"name": "c", "methods": ["random", "ranodm"]}
    with pytest.raises(ConfigError, match=r"comparisons\.0\.methods\.1: .*registered methods"):
        from_mapping(Experiment, {"name": "e", "comparisons": [comparison]}, "e.yaml")


def write_example(directory: Path) -> str:
    """The example method of docs/methods.md as module `blind_bandit` in `directory`."""
    text = (ROOT / "docs" / "methods.md").read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    (directory / f"{EXAMPLE}.py").write_text(code)
    return f"{EXAMPLE}:BlindBandit"


@pytest.fixture
def example(tmp_path, monkeypatch):
    """The docs' example importable from a temporary directory; the registry restored after."""
    monkeypatch.syspath_prepend(str(tmp_path))
    reference = write_example(tmp_path)
    yield reference
    registry.reset()


def test_a_method_from_outside_registers_and_conforms(example, tmp_path):
    module, _, attribute = example.partition(":")
    cls = getattr(importlib.import_module(module), attribute)
    assert registry.register(cls) is cls
    assert EXAMPLE in registry.names() and registry.label(EXAMPLE) == "Blind bandit"
    conformance.check_all(EXAMPLE, tmp_path)
    # its section is part of the robot configuration: defaulted, set from YAML, checked
    assert with_overrides(RobotConfig(), {"method.name": EXAMPLE}).blind_bandit.epsilon == 0.2
    data = yaml.safe_load(default_config_path().read_text())
    data["method"]["name"] = EXAMPLE
    data[EXAMPLE] = {"epsilon": 0.5}
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(data))
    config = load(RobotConfig, tmp_path / "robot.yaml")
    assert config.blind_bandit.epsilon == 0.5
    assert RobotBatch(config, conformance.GEOMETRY, [0], [0], dt=DT).method.epsilon == 0.5
    with pytest.raises(ConfigError, match=r"blind_bandit\.epsilon: .*less than or equal to 1"):
        with_overrides(config, {"blind_bandit.epsilon": 2.0})
    with pytest.raises(ConfigError, match=r"blind_bandit\.epsilom: Extra inputs"):
        from_mapping(RobotConfig, {EXAMPLE: {"epsilom": 0.5}})
    with pytest.raises(registry.RegistryError, match="already registered"):
        registry.register(type("BlindBandit", (cls,), {}))
    registry.unregister(EXAMPLE)
    with pytest.raises(ConfigError, match=r"blind_bandit: Extra inputs"):
        load(RobotConfig, tmp_path / "robot.yaml")


def fake_entry_points(monkeypatch, *entries: tuple[str, str]) -> None:
    def entry_points(**selection):
        assert selection == {"group": registry.ENTRY_POINT_GROUP}
        return [
            importlib.metadata.EntryPoint(name, value, registry.ENTRY_POINT_GROUP)
            for name, value in entries
        ]

    monkeypatch.setattr(importlib.metadata, "entry_points", entry_points)
    registry.reset()


def test_an_entry_point_is_honoured(example, monkeypatch):
    fake_entry_points(monkeypatch, (EXAMPLE, example))
    assert registry.names()[-1] == EXAMPLE
    assert registry.section(EXAMPLE).__name__ == "BlindBanditConfig"
    config = with_overrides(RobotConfig(), {"method.name": EXAMPLE})
    assert type(RobotBatch(config, conformance.GEOMETRY, [0], [0], dt=DT).method).name == EXAMPLE


def test_a_bad_entry_point_is_a_clear_error(example, monkeypatch):
    fake_entry_points(monkeypatch, ("bandit", example))
    with pytest.raises(registry.RegistryError, match="the class's name is 'blind_bandit'"):
        registry.names()
    fake_entry_points(monkeypatch, (EXAMPLE, "no_such_module:Thing"))
    with pytest.raises(registry.RegistryError, match="cannot be loaded"):
        registry.names()


def test_a_method_may_not_take_another_methods_section(example):
    from swarm_rl.config import UCBConfig
    from swarm_rl.methods import Method

    class Thief(Method):
        name = "thief"
        label = "Thief"
        sections = {"ucb": UCBConfig, "council": RobotConfig}  # noqa: RUF012

    with pytest.raises(registry.RegistryError, match="section 'council' is already modular's"):
        registry.register(Thief)
    Thief.sections = {"method": UCBConfig}
    with pytest.raises(registry.RegistryError, match="'method' must be a new Config"):
        registry.register(Thief)
