"""The method registry: every collision-avoidance method, declared once, by name.

A method is a `swarm_rl.methods.Method` subclass whose class attributes are
its declaration: ``name``, ``label``, ``learns``, ``action_space``,
``state_name``, ``sections`` (the robot-configuration sections it reads and
their `Config` classes) and ``layouts()`` (its stored states and table shapes
per robot, per ``method.state`` setting). Everything else (configuration
validation, the experiment schema, the claims' labels, the memory table,
persistence, benchmarks, tests) asks this module instead of naming methods.

Three ways in, in this order:

- the built-in methods (`BUILTIN`, "module:Class" references);
- the entry point group ``swarm_rl.methods`` of installed distributions, each
  entry named as its method and pointing at its class, e.g. in a
  ``pyproject.toml``: ``[project.entry-points."swarm_rl.methods"]``
  ``my_method = "my_package.my_method:MyMethod"``;
- `register(cls)` at run time (also a class decorator).

The registry fills itself on the first question (importing the methods
lazily, so that ``swarm_rl.config`` stays light), and `reset` empties it
(tests). See docs/methods.md for a worked example.
"""

from __future__ import annotations

import importlib
import importlib.metadata
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from swarm_contracts.configio import Config

    from .methods.base import Method

__all__ = [
    "BUILTIN",
    "ENTRY_POINT_GROUP",
    "RegistryError",
    "check_name",
    "get",
    "label",
    "learning_names",
    "methods",
    "names",
    "register",
    "reset",
    "section",
    "sections",
    "unregister",
]

ENTRY_POINT_GROUP = "swarm_rl.methods"
BUILTIN = (
    "swarm_rl.methods.random:RandomMethod",
    "swarm_rl.methods.dynamic_window:DynamicWindowMethod",
    "swarm_rl.methods.modular:ModularMethod",
    "swarm_rl.methods.r_learning:RLearningMethod",
    "swarm_rl.methods.q_learning_ct:QLearningCTMethod",
    "swarm_rl.methods.r_learning_algorithmic:RLearningAlgorithmicMethod",
)
"""The methods of this package, one file each under ``swarm_rl/methods/``, in the order
tables and figures list them."""
ACTION_SPACES = ("vectorial", "algorithmic")
CORE_SECTIONS = frozenset({"foraging", "avoidance", "method", "reward"})
"""Robot-configuration sections shared by every method (no method may claim them)."""

_methods: dict[str, type[Method]] = {}
_state = {"loaded": False, "loading": False}


class RegistryError(ValueError):
    """A method cannot be registered, or a name is not a registered method."""


def _resolve(reference: str) -> object:
    module, _, attribute = reference.partition(":")
    return getattr(importlib.import_module(module), attribute)


def _entry_points() -> list:
    # read through the module attribute, so that a test can stand in for it
    return list(importlib.metadata.entry_points(group=ENTRY_POINT_GROUP))


def _load() -> None:
    if _state["loaded"] or _state["loading"]:
        return
    _state["loading"] = True
    try:
        for reference in BUILTIN:
            _add(_resolve(reference), "built-in")
        for entry in _entry_points():
            try:
                cls = entry.load()
            except Exception as error:
                raise RegistryError(
                    f"entry point {entry.name} = {entry.value} ({ENTRY_POINT_GROUP}): cannot be "
                    f"loaded: {error}"
                ) from error
            if getattr(cls, "name", None) != entry.name:
                raise RegistryError(
                    f"entry point {entry.name} = {entry.value} ({ENTRY_POINT_GROUP}): the class's "
                    f"name is {getattr(cls, 'name', None)!r}, not {entry.name!r}"
                )
            _add(cls, f"entry point {entry.value}")
        _state["loaded"] = True
    finally:
        _state["loading"] = False


def _check(cls: type) -> None:
    from swarm_contracts.configio import Config

    from .methods.base import Method

    where = getattr(cls, "__qualname__", repr(cls))
    if not (isinstance(cls, type) and issubclass(cls, Method)):
        raise RegistryError(f"{where}: a method must be a subclass of swarm_rl.methods.Method")
    if not isinstance(cls.name, str) or not cls.name.isidentifier():
        raise RegistryError(f"{where}: name must be an identifier, got {cls.name!r}")
    if cls.action_space not in ACTION_SPACES:
        raise RegistryError(f"{cls.name}: action_space must be one of {ACTION_SPACES}")
    layouts = cls.layouts()
    if not any(layout.implemented for layout in layouts.values()):
        raise RegistryError(f"{cls.name}: layouts() must give at least one runnable layout")
    for key, config_class in cls.sections.items():
        if key in CORE_SECTIONS or not issubclass(config_class, Config):
            raise RegistryError(f"{cls.name}: section {key!r} must be a new Config subclass")
        for other in _methods.values():
            theirs = other.sections.get(key)
            if theirs is not None and theirs is not config_class and other.name != cls.name:
                raise RegistryError(
                    f"{cls.name}: section {key!r} is already {other.name}'s, of another class"
                )


def _add(cls: type, origin: str, replace: bool = False) -> None:
    _check(cls)
    if cls.name in _methods and not replace and _methods[cls.name] is not cls:
        raise RegistryError(f"method {cls.name!r} ({origin}) is already registered")
    _methods[cls.name] = cls


def register(cls: type[Method], *, replace: bool = False) -> type[Method]:
    """Register method class `cls` under ``cls.name``; returns `cls` (a decorator too).

    A name already taken by another class is an error unless `replace`.
    """
    _load()
    _add(cls, "register()", replace)
    return cls


def unregister(name: str) -> None:
    """Forget method `name` (tests; a built-in comes back after `reset`)."""
    _load()
    _methods.pop(name, None)


def reset() -> None:
    """Empty the registry; the next question reloads built-ins and entry points."""
    _methods.clear()
    _state["loaded"] = False


def methods() -> tuple[type[Method], ...]:
    """Every registered method class, built-ins first, in registration order."""
    _load()
    return tuple(_methods.values())


def names() -> tuple[str, ...]:
    """Every registered method name, built-ins first."""
    return tuple(cls.name for cls in methods())


def learning_names() -> tuple[str, ...]:
    """The registered methods that learn (they have a learning phase in experiments)."""
    return tuple(cls.name for cls in methods() if cls.learns)


def check_name(name: str) -> str:
    """`name` if it is a registered method; else a `RegistryError` listing the known names."""
    _load()
    if name not in _methods:
        raise RegistryError(
            f"unknown method {name!r}; registered methods: {', '.join(_methods)}"
            f" (others register through the {ENTRY_POINT_GROUP!r} entry point group)"
        )
    return name


def get(name: str) -> type[Method]:
    """The class of method `name` (`RegistryError` when unknown)."""
    return _methods[check_name(name)]


def label(name: str) -> str:
    """Method `name`'s label for tables and figures (the name itself when unknown)."""
    _load()
    cls = _methods.get(name)
    return cls.label if cls is not None else name


def sections() -> dict[str, type[Config]]:
    """Every method's robot-configuration section and its class, in registration order."""
    out: dict[str, type[Config]] = {}
    for cls in methods():
        for key, config_class in cls.sections.items():
            out.setdefault(key, config_class)
    return out


def section(key: str) -> type[Config] | None:
    """The class of robot-configuration section `key`, None when no method declares it."""
    return sections().get(key)
