"""Typed, frozen configuration loaded from YAML: one source of truth for every setting.

Each group of settings is a `Config` subclass (a frozen pydantic model with a
docstring per field). Loading is strict:

- an unknown key is an error (no silent default for a typo);
- a value of the wrong type is an error (``"0.3"`` is not a number, ``1.5`` is
  not an integer, ``true`` is not a number);
- a value outside the field's range is an error;

and every error names the file and the dotted key. The same field tree
generates command-line flags and ROS parameters (`fields`, `with_overrides`),
so no setting is declared twice.

This module is shared by `sim_world` and `swarm_rl` and imports neither.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar, get_args, get_origin

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

__all__ = [
    "Config",
    "ConfigError",
    "FieldInfo",
    "add_arguments",
    "fields",
    "from_mapping",
    "load",
    "overrides_from_arguments",
    "packaged_config",
    "parameter_arguments",
    "skipped",
    "with_overrides",
]

C = TypeVar("C", bound="Config")


class Config(BaseModel):
    """Base of every configuration group: frozen, strict, unknown keys rejected."""

    model_config = ConfigDict(
        extra="forbid", strict=True, frozen=True, use_attribute_docstrings=True
    )


class ConfigError(ValueError):
    """A configuration file or value is invalid; the message names the source and key."""


def _tuples(value: Any) -> Any:
    # YAML gives lists; configuration sequences are tuples so that configs stay
    # hashable and immutable.
    if isinstance(value, list):
        return tuple(_tuples(v) for v in value)
    if isinstance(value, dict):
        return {k: _tuples(v) for k, v in value.items()}
    return value


def _describe(error: ValidationError, source: str, key_prefix: str = "") -> str:
    lines = []
    for item in error.errors():
        key = key_prefix + ".".join(str(part) for part in item["loc"]) or "<top level>"
        got = item.get("input")
        shown = "" if isinstance(got, dict) else f" (got {got!r})"
        lines.append(f"{source}: {key}: {item['msg']}{shown}")
    return "\n".join(lines)


def from_mapping(
    cls: type[C], data: Mapping[str, Any] | None, source: str = "<mapping>", key_prefix: str = ""
) -> C:
    """Validate a plain mapping (as YAML gives) into `cls`; `source` names it in errors.

    `key_prefix` is put before every dotted key in the messages (``world.``
    for the ROS parameters ``world.<key>``).
    """
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise ConfigError(f"{source}: expected a mapping of settings, got {type(data).__name__}")
    try:
        return cls.model_validate(_tuples(dict(data)))
    except ValidationError as error:
        raise ConfigError(_describe(error, source, key_prefix)) from None


def load(cls: type[C], path: str | os.PathLike[str], section: str | None = None) -> C:
    """Load `cls` from a YAML file, or from its top-level key `section`."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as error:
        raise ConfigError(f"{path}: cannot read: {error.strerror}") from None
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: not valid YAML: {error}") from None
    if section is not None:
        if not isinstance(data, Mapping) or section not in data:
            raise ConfigError(f"{path}: no top-level key {section!r}")
        data = data[section]
        return from_mapping(cls, data, f"{path} [{section}]")
    return from_mapping(cls, data, str(path))


CHECKOUT = Path(__file__).resolve().parents[1]
"""The source checkout this module is in (its top level holds config/)."""


def packaged_config(filename: str) -> Path:
    """The project's YAML file `filename`: this checkout's ``config/``, else an installed one.

    setup.py installs ``config/*.yaml`` to ``<prefix>/share/swarm_rl/config/``;
    the prefixes tried are this interpreter's and those of ``AMENT_PREFIX_PATH``.
    """
    # swarm_contracts/ sits at the checkout's top level, next to config/ (in an
    # installed copy this path does not exist and the share folders are tried).
    candidates = [CHECKOUT / "config" / filename]
    prefixes = [sys.prefix, *os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep)]
    candidates += [Path(p, "share", "swarm_rl", "config", filename) for p in prefixes if p]
    for path in candidates:
        if path.is_file():
            return path
    raise ConfigError(f"{filename} not found; looked in: " + ", ".join(map(str, candidates)))


@dataclass(frozen=True)
class FieldInfo:
    """One leaf setting of a configuration tree."""

    name: str
    """Dotted key, e.g. ``sensor.range_max``."""
    annotation: Any
    """The field's type (float, int, bool, str, a Literal, a tuple type)."""
    default: Any
    """The value in the given configuration instance."""
    description: str
    """The field's docstring."""
    metadata: tuple[Any, ...] = ()
    """The field's constraints (``annotated_types`` ``Ge``, ``Gt``, ``Le``, ``Lt``, ...)."""


def fields(config: Config, prefix: str = "") -> Iterator[FieldInfo]:
    """Every leaf setting of `config`, depth first, in declaration order (then its extra
    sections, in order)."""
    for name, info in type(config).model_fields.items():
        value = getattr(config, name)
        key = f"{prefix}{name}"
        if isinstance(value, Config):
            yield from fields(value, key + ".")
        else:
            description = (info.description or "").strip()
            yield FieldInfo(key, info.annotation, value, description, tuple(info.metadata))
    # sections a model admits beyond its declared fields (the robot's method sections)
    for name, value in (config.model_extra or {}).items():
        if isinstance(value, Config):
            yield from fields(value, f"{prefix}{name}.")


def with_overrides(
    config: C, overrides: Mapping[str, Any], source: str = "overrides", key_prefix: str = ""
) -> C:
    """A copy of `config` with dotted keys replaced, validated like a file (see `from_mapping`)."""
    data = config.model_dump()
    for key, value in overrides.items():
        node = data
        parts = key.split(".")
        for part in parts[:-1]:
            if not isinstance(node.get(part), dict):
                raise ConfigError(f"{source}: {key_prefix}{key}: no such setting")
            node = node[part]
        if parts[-1] not in node or isinstance(node[parts[-1]], dict):
            raise ConfigError(f"{source}: {key_prefix}{key}: no such setting")
        node[parts[-1]] = value
    return from_mapping(type(config), data, source, key_prefix)


def _boolean(text: str) -> bool:
    words = {"true": True, "false": False, "1": True, "0": False}
    if text.lower() not in words:
        raise ValueError(f"not a boolean: {text!r}")
    return words[text.lower()]


def _parser_for(annotation: Any) -> Any:
    origin = get_origin(annotation)
    if annotation is bool:
        return _boolean
    if annotation in (int, float, str):
        return annotation
    if origin is not None and get_args(annotation):
        args = get_args(annotation)
        if origin is tuple:
            inner = _parser_for(args[0])
            return lambda text: tuple(inner(part) for part in text.split(","))
        return type(args[0])  # Literal[...] of one type
    return str


def skipped(key: str, skip: tuple[str, ...]) -> bool:
    """Whether dotted `key` is one of `skip` (keys, or prefixes ending in ".")."""
    return any(key == s or (s.endswith(".") and key.startswith(s)) for s in skip)


def add_arguments(
    parser: argparse.ArgumentParser,
    config: Config,
    prefix: str = "",
    skip: tuple[str, ...] = (),
) -> None:
    """Add one ``--dotted.key`` flag per leaf setting of `config` (default: unchanged).

    `skip`: dotted keys (or key prefixes ending in ".") that get no flag.
    """
    group = parser.add_argument_group(f"{prefix or 'settings'} (from the configuration)")
    for info in fields(config):
        if skipped(info.name, skip):
            continue
        group.add_argument(
            f"--{prefix}{info.name}",
            dest=f"cfg:{prefix}{info.name}",
            type=_parser_for(info.annotation),
            default=None,
            metavar=type(info.default).__name__.upper(),
            help=f"{info.description} [default: {info.default}]",
        )


def overrides_from_arguments(namespace: argparse.Namespace, prefix: str = "") -> dict[str, Any]:
    """The settings given on the command line, as dotted keys for `with_overrides`."""
    head = f"cfg:{prefix}"
    return {
        key[len(head) :]: value
        for key, value in vars(namespace).items()
        if key.startswith(head) and value is not None
    }


def _yaml_text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = repr(value)  # exact; YAML 1.1 reads 1e-05 as a string, 1.0e-05 as a float
        mantissa, _, exponent = text.partition("e")
        if exponent and "." not in mantissa:
            text = f"{mantissa}.0e{exponent}"
        return text
    if isinstance(value, tuple):  # of scalars: a YAML flow sequence
        return "[" + ", ".join(_yaml_text(v) for v in value) + "]"
    return str(value)


def parameter_arguments(overrides: Mapping[str, Any], prefix: str = "") -> list[str]:
    """ROS arguments ``-p PREFIX.KEY:=VALUE`` for dotted-key `overrides`.

    A node's generated parameters (`swarm_contracts.ros.params.configure`)
    read them back as the same values: how a launcher hands the settings it
    was given to the nodes it starts (without importing rclpy itself).
    """
    out: list[str] = []
    for key, value in overrides.items():
        out += ["-p", f"{prefix}{key}:={_yaml_text(value)}"]
    return out
