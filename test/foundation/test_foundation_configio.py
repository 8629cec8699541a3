"""The typed configuration loader: strict, frozen, and its errors name the file and key."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Annotated, Literal

import pytest
from pydantic import Field

from swarm_contracts.configio import (
    Config,
    ConfigError,
    add_arguments,
    fields,
    from_mapping,
    load,
    overrides_from_arguments,
    with_overrides,
)


class Sensor(Config):
    """A sample settings group."""

    range_max: Annotated[float, Field(gt=0)] = 0.255
    """Range, m."""
    count: Annotated[int, Field(ge=1)] = 8
    """Number of sensors."""


class Sample(Config):
    """A sample configuration tree."""

    arena: Literal["arena1", "arena2"] = "arena1"
    """Which arena."""
    enabled: bool = True
    """Whether it is on."""
    angles_deg: tuple[float, ...] = (0.0, 45.0)
    """Angles, degrees."""
    sensor: Sensor = Sensor()
    """The sensor group."""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "sample.yaml"
    path.write_text(text)
    return path


def test_loads_nested_values_and_keeps_defaults(tmp_path: Path) -> None:
    config = load(Sample, _write(tmp_path, "sensor:\n  range_max: 1\nangles_deg: [10, 20.5]\n"))
    assert config.sensor.range_max == 1.0
    assert config.sensor.count == 8
    assert config.angles_deg == (10.0, 20.5)
    with pytest.raises(ValueError):
        config.arena = "arena2"  # frozen


@pytest.mark.parametrize(
    ("text", "key", "words"),
    [
        ("sensor:\n  range_mx: 0.3\n", "sensor.range_mx", "Extra inputs"),
        ("sensor:\n  range_max: '0.3'\n", "sensor.range_max", "valid number"),
        ("sensor:\n  range_max: -1\n", "sensor.range_max", "greater than 0"),
        ("sensor:\n  count: 1.5\n", "sensor.count", "valid integer"),
        ("enabled: 1\n", "enabled", "valid boolean"),
        ("arena: arena9\n", "arena", "arena1"),
    ],
)
def test_errors_name_file_and_key(tmp_path: Path, text: str, key: str, words: str) -> None:
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError) as error:
        load(Sample, path)
    message = str(error.value)
    assert message.startswith(f"{path}: {key}: ")
    assert words in message


def test_unreadable_and_malformed_files(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        load(Sample, tmp_path / "missing.yaml")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load(Sample, _write(tmp_path, "sensor: [unclosed\n"))
    with pytest.raises(ConfigError, match="expected a mapping"):
        load(Sample, _write(tmp_path, "- 1\n- 2\n"))
    with pytest.raises(ConfigError, match="no top-level key 'world'"):
        load(Sample, _write(tmp_path, "arena: arena1\n"), section="world")


def test_fields_and_overrides_follow_the_tree() -> None:
    config = Sample()
    names = [info.name for info in fields(config)]
    assert names == ["arena", "enabled", "angles_deg", "sensor.range_max", "sensor.count"]
    assert next(i for i in fields(config) if i.name == "sensor.count").description == (
        "Number of sensors."
    )
    changed = with_overrides(config, {"sensor.count": 4, "arena": "arena2"})
    assert (changed.sensor.count, changed.arena) == (4, "arena2")
    assert config.sensor.count == 8
    with pytest.raises(ConfigError, match=r"sensor\.cout: no such setting"):
        with_overrides(config, {"sensor.cout": 4})
    with pytest.raises(ConfigError, match="sensor: no such setting"):
        with_overrides(config, {"sensor": 4})
    with pytest.raises(ConfigError, match=r"overrides: sensor\.count: Input should be greater"):
        with_overrides(config, {"sensor.count": 0})


def test_command_line_flags_are_generated_from_the_fields() -> None:
    parser = argparse.ArgumentParser()
    add_arguments(parser, Sample())
    args = parser.parse_args(["--sensor.count", "3", "--enabled", "false", "--angles_deg", "1,2"])
    overrides = overrides_from_arguments(args)
    assert overrides == {"sensor.count": 3, "enabled": False, "angles_deg": (1.0, 2.0)}
    assert with_overrides(Sample(), overrides).sensor.count == 3
    with pytest.raises(SystemExit):
        parser.parse_args(["--sensor.count", "three"])
    with pytest.raises(SystemExit):
        parser.parse_args(["--enabled", "maybe"])


def test_from_mapping_names_its_source() -> None:
    with pytest.raises(ConfigError, match=r"^ros params: sensor.count: "):
        from_mapping(Sample, {"sensor": {"count": "x"}}, "ros params")


def test_packaged_config_prefers_the_checkout_then_installed_prefixes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from swarm_contracts.configio import packaged_config

    root = Path(__file__).resolve().parents[2]
    assert packaged_config("world.yaml") == root / "config" / "world.yaml"
    installed = tmp_path / "share" / "swarm_rl" / "config" / "only_installed.yaml"
    installed.parent.mkdir(parents=True)
    installed.write_text("{}\n")
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path))
    assert packaged_config("only_installed.yaml") == installed
    with pytest.raises(ConfigError, match=r"nowhere\.yaml not found; looked in: "):
        packaged_config("nowhere.yaml")


def _differences(a: dict, b: dict, prefix: str = "") -> list[str]:
    out = []
    for key in sorted(set(a) | set(b)):
        x, y = a.get(key), b.get(key)
        if isinstance(x, dict) and isinstance(y, dict):
            out += _differences(x, y, f"{prefix}{key}.")
        elif x != y:
            out.append(f"{prefix}{key}: class {x!r}, YAML {y!r}")
    return out


def test_the_packaged_yaml_files_hold_the_classes_defaults() -> None:
    # Every default is written twice, as the field's default and in the YAML
    # (issue 14): they must not drift apart. (The arenas exist only in YAML.)
    from sim_world.config import WorldFile
    from sim_world.config import default_config_path as world_yaml
    from swarm_contracts.ros.settings import RosFile
    from swarm_contracts.ros.settings import default_config_path as ros_yaml
    from swarm_rl.config import RobotConfig
    from swarm_rl.config import default_config_path as robot_yaml

    world = load(WorldFile, world_yaml())
    pairs = [
        (RobotConfig(), load(RobotConfig, robot_yaml())),
        (RosFile(), load(RosFile, ros_yaml())),
        (WorldFile(arenas=world.arenas), world),
    ]
    for default, packaged in pairs:
        assert _differences(default.model_dump(), packaged.model_dump()) == []
