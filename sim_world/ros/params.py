"""ROS parameters generated from the configuration tree (`sim_world.configio`).

A node calls `declare(node, config, prefix)` once per settings group: every
leaf setting becomes one read-only parameter, named by its dotted key (with
`prefix`), typed from the field, described by the field's docstring, and
defaulting to the value in `config` (the YAML the node was started with).
`overrides(node, config, prefix)` then returns the values a user changed (with
``-p key:=value`` or ``--params-file``) for `configio.with_overrides`, which
validates them exactly as it validates a YAML file. Nothing is declared by
hand, so a setting cannot exist in YAML and be missing as a parameter.

Settings that ROS parameters cannot hold natively (nested sequences, optional
values) are string parameters holding YAML text, e.g. ``"[[0.6, 0.6]]"``.
"""

from __future__ import annotations

from typing import Any, Literal, get_args, get_origin

import yaml
from rcl_interfaces.msg import ParameterDescriptor, ParameterType

from sim_world import configio

_SCALARS = {
    bool: ParameterType.PARAMETER_BOOL,
    int: ParameterType.PARAMETER_INTEGER,
    float: ParameterType.PARAMETER_DOUBLE,
    str: ParameterType.PARAMETER_STRING,
}
_ARRAYS = {
    bool: ParameterType.PARAMETER_BOOL_ARRAY,
    int: ParameterType.PARAMETER_INTEGER_ARRAY,
    float: ParameterType.PARAMETER_DOUBLE_ARRAY,
    str: ParameterType.PARAMETER_STRING_ARRAY,
}


def _kind(annotation: Any, value: Any) -> tuple[int, str]:
    """The parameter type for a field, and a note for its description."""
    if annotation in _SCALARS:
        return _SCALARS[annotation], ""
    origin, args = get_origin(annotation), get_args(annotation)
    if origin is Literal and len({type(a) for a in args}) == 1 and type(args[0]) in _SCALARS:
        return _SCALARS[type(args[0])], "one of: " + ", ".join(str(a) for a in args)
    if origin is tuple and args and all(a in _ARRAYS for a in args if a is not Ellipsis):
        inner = {a for a in args if a is not Ellipsis}
        if len(inner) == 1 and value:
            return _ARRAYS[inner.pop()], ""
    return ParameterType.PARAMETER_STRING, "YAML text"


def _to_ros(kind: int, value: Any) -> Any:
    if kind == ParameterType.PARAMETER_STRING and not isinstance(value, str):
        return yaml.safe_dump(_lists(value), default_flow_style=True).strip()
    if kind == ParameterType.PARAMETER_DOUBLE:
        return float(value)
    if kind == ParameterType.PARAMETER_DOUBLE_ARRAY:
        return [float(v) for v in value]
    if kind in _ARRAYS.values():
        return list(value)
    return value


def _lists(value: Any) -> Any:
    if isinstance(value, configio.Config):
        return _lists(value.model_dump())
    if isinstance(value, dict):
        return {k: _lists(v) for k, v in value.items()}
    if isinstance(value, tuple | list):
        return [_lists(v) for v in value]
    return value


def _from_ros(kind: int, text_field: bool, value: Any) -> Any:
    if text_field and kind == ParameterType.PARAMETER_STRING:
        return yaml.safe_load(value)
    if kind in _ARRAYS.values():
        return tuple(value)
    return value


def declare(node: Any, config: configio.Config, prefix: str = "") -> None:
    """Declare one read-only parameter per leaf setting of `config` on `node`."""
    for info in configio.fields(config):
        kind, note = _kind(info.annotation, info.default)
        description = info.description + (f" ({note})" if note else "")
        descriptor = ParameterDescriptor(
            name=prefix + info.name, type=kind, description=description, read_only=True
        )
        if note.startswith("one of"):
            descriptor.additional_constraints = note
        node.declare_parameter(prefix + info.name, _to_ros(kind, info.default), descriptor)


def overrides(node: Any, config: configio.Config, prefix: str = "") -> dict[str, Any]:
    """The settings whose parameter differs from `config`, as dotted keys (without `prefix`)."""
    out: dict[str, Any] = {}
    for info in configio.fields(config):
        kind, note = _kind(info.annotation, info.default)
        value = node.get_parameter(prefix + info.name).value
        if value != _to_ros(kind, info.default):
            out[info.name] = _from_ros(kind, note == "YAML text" and isinstance(value, str), value)
    return out


def configure(node: Any, config: configio.Config, prefix: str = "") -> configio.Config:
    """Declare `config`'s parameters on `node` and return `config` with the user's overrides."""
    declare(node, config, prefix)
    return configio.with_overrides(
        config, overrides(node, config, prefix), f"ROS parameters of {node.get_name()}"
    )
