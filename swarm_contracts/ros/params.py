"""ROS parameters generated from the configuration tree (`swarm_contracts.configio`).

A node calls `configure(node, config, prefix)` once per settings group: every
leaf setting becomes one read-only parameter, named by its dotted key (with
`prefix`), typed from the field, described by the field's docstring, and
defaulting to the value in `config` (the YAML the node was started with).
`configure` first takes the values a user gave (with
``-p key:=value`` or ``--params-file``) under `prefix` and validates them
with `configio.with_overrides`, exactly as it validates a YAML file: an
unknown key (a typo such as ``world.pucks.cout``), a value of the wrong type
or out of range is a `configio.ConfigError` naming the parameter, before
anything is declared. An integer is accepted where a float is declared
(``-p arena.duration:=60``) and declared as the float. The field's bounds
(``ge``, ``gt``, ``le``, ``lt``) are the descriptor's ``floating_point_range``
or ``integer_range`` (the inclusive hull: an exclusive bound is spelled out
in ``additional_constraints``). Nothing is declared by hand, so a setting
cannot exist in YAML and be missing as a parameter.

Settings that ROS parameters cannot hold natively (nested sequences, optional
values) are string parameters holding YAML text, e.g. ``"[[0.6, 0.6]]"``.
"""

from __future__ import annotations

import difflib
import math
from typing import Any, Literal, get_args, get_origin

import yaml
from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
)
from rclpy.parameter import Parameter

from swarm_contracts import configio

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


_INT64 = 2**63 - 1
_BOUNDS = (("ge", ">="), ("gt", ">"), ("le", "<="), ("lt", "<"))


def _bounds(info: configio.FieldInfo, integer: bool) -> tuple[Any, Any, str]:
    """The field's lower and upper bounds (None: open) and their text, e.g. ``> 0, <= 10``."""
    low = high = None
    text = []
    for constraint in info.metadata:
        for attr, op in _BOUNDS:
            bound = getattr(constraint, attr, None)
            if bound is None:
                continue
            text.append(f"{op} {bound}")
            if attr in ("ge", "gt"):
                low = bound + 1 if attr == "gt" and integer else bound
            else:
                high = bound - 1 if attr == "lt" and integer else bound
    return low, high, ", ".join(text)


def descriptor(info: configio.FieldInfo, name: str) -> ParameterDescriptor:
    """The read-only descriptor of `info`'s parameter: type, docstring, choices and range."""
    kind, note = _kind(info.annotation, info.default)
    described = ParameterDescriptor(
        name=name,
        type=kind,
        description=info.description + (f" ({note})" if note else ""),
        read_only=True,
    )
    low, high, text = _bounds(info, kind == ParameterType.PARAMETER_INTEGER)
    constraints = [note] if note.startswith("one of") else []
    if text and kind == ParameterType.PARAMETER_DOUBLE:
        described.floating_point_range = [FloatingPointRange(
            from_value=-math.inf if low is None else float(low),
            to_value=math.inf if high is None else float(high), step=0.0,
        )]  # fmt: skip
        constraints.append(text)
    elif text and kind == ParameterType.PARAMETER_INTEGER:
        described.integer_range = [IntegerRange(
            from_value=-_INT64 - 1 if low is None else int(low),
            to_value=_INT64 if high is None else int(high), step=1,
        )]  # fmt: skip
        constraints.append(text)
    described.additional_constraints = "; ".join(constraints)
    return described


def given(node: Any) -> dict[str, Parameter]:
    """The parameter values given to `node` (``-p``, ``--params-file``), by name."""
    # rclpy keeps them in this attribute (Dashing to Kilted) and reads it in
    # declare_parameter; there is no public accessor.
    return node._parameter_overrides


def _source(node: Any) -> str:
    return f"ROS parameters of {node.get_name()}"


def _from_ros(info: configio.FieldInfo, name: str, value: Any, source: str) -> Any:
    """A given parameter value as the configuration wants it (YAML text parsed, ints as floats)."""
    kind, note = _kind(info.annotation, info.default)
    if note == "YAML text" and isinstance(value, str):
        try:
            return yaml.safe_load(value)
        except yaml.YAMLError as error:
            problem = str(getattr(error, "problem", "") or error).splitlines()[0]
            raise configio.ConfigError(f"{source}: {name}: not valid YAML ({problem})") from None
    if kind == ParameterType.PARAMETER_DOUBLE and type(value) is int:
        return float(value)
    if kind == ParameterType.PARAMETER_DOUBLE_ARRAY and isinstance(value, list | tuple):
        return tuple(float(v) if type(v) is int else v for v in value)
    if isinstance(value, list):
        return tuple(value)
    return value


def _unknown(source: str, name: str, prefix: str, known: dict[str, Any]) -> configio.ConfigError:
    close = difflib.get_close_matches(name, [prefix + k for k in known], n=1)
    hint = f" (did you mean {close[0]}?)" if close else ""
    return configio.ConfigError(f"{source}: {name}: no such parameter{hint}")


def configure(node: Any, config: configio.Config, prefix: str) -> configio.Config:
    """`config` with the parameters given under `prefix`, validated; then declare them all.

    Raises `configio.ConfigError` (naming the parameter) for an unknown
    parameter under `prefix` or a bad value; see the module docstring.
    """
    source, overrides = _source(node), given(node)
    known = {info.name: info for info in configio.fields(config)}
    changes = {}
    for name, parameter in overrides.items():
        if not name.startswith(prefix):
            continue
        key = name[len(prefix) :]
        if key not in known:
            raise _unknown(source, name, prefix, known)
        changes[key] = _from_ros(known[key], name, parameter.value, source)
    effective = configio.with_overrides(config, changes, source, prefix)
    values = {info.name: info.default for info in configio.fields(effective)}
    for key in changes:  # declared as validated, in the parameter's own type
        kind, _ = _kind(known[key].annotation, known[key].default)
        overrides[prefix + key] = Parameter(prefix + key, value=_to_ros(kind, values[key]))
    for info in known.values():
        kind, _ = _kind(info.annotation, info.default)
        name = prefix + info.name
        node.declare_parameter(name, _to_ros(kind, info.default), descriptor(info, name))
    return effective


def scalar(node: Any, name: str, default: Any, description: str, low: int | None = None) -> Any:
    """Declare one read-only parameter of `default`'s type (an int given for a float is fine).

    Raises `configio.ConfigError` when the given value has another type or
    is below `low`.
    """
    overrides = given(node)
    value = overrides[name].value if name in overrides else default
    if isinstance(default, float) and type(value) is int:
        value = float(value)
        overrides[name] = Parameter(name, value=value)
    wanted = type(default).__name__
    if type(value) is not type(default):
        raise configio.ConfigError(f"{_source(node)}: {name}: expected {wanted}, got {value!r}")
    if low is not None and value < low:
        raise configio.ConfigError(f"{_source(node)}: {name}: must be >= {low} (got {value!r})")
    described = ParameterDescriptor(description=description, read_only=True)
    if low is not None:
        described.integer_range = [IntegerRange(from_value=low, to_value=_INT64, step=1)]
        described.additional_constraints = f">= {low}"
    return node.declare_parameter(name, default, described).value
