"""Finding and loading the argos backend's compiled extension (lazily, on first use).

The extension (``_native``, built from ``sim_world/argos/native/`` by
``tools/argos.sh``) lives in the ARGoS install prefix, ``.argos/`` at the
checkout's root unless ``SWARM_ARGOS_PREFIX`` names another.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import os
import sys
from pathlib import Path
from types import ModuleType

__all__ = [
    "FOOTBOT_RADIUS",
    "ArgosUnavailableError",
    "available",
    "library_path",
    "load",
    "prefix",
]

FOOTBOT_RADIUS = 0.085036758
"""The body radius of the plugin's Krembot (a foot-bot body), ARGoS m (footbot_entity.cpp)."""

_module: ModuleType | None = None


class ArgosUnavailableError(RuntimeError):
    """The argos backend's extension is not built here."""


def prefix() -> Path:
    """The ARGoS install prefix: ``$SWARM_ARGOS_PREFIX``, else the checkout's ``.argos/``."""
    given = os.environ.get("SWARM_ARGOS_PREFIX")
    return Path(given) if given else Path(__file__).resolve().parents[2] / ".argos"


def library_path() -> Path | None:
    """The built extension's file, or None when it is not built."""
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = prefix() / "python" / f"_native{suffix}"
        if path.is_file():
            return path
    return None


def available() -> bool:
    """Whether the extension is built (it is not imported)."""
    return library_path() is not None


def load() -> ModuleType:
    """The extension module, imported on the first call.

    Raises `ArgosUnavailableError`, saying how to build it, when it is missing.
    """
    global _module
    if _module is not None:
        return _module
    path = library_path()
    if path is None:
        raise ArgosUnavailableError(
            f"world.backend argos: the ARGoS extension is not built (looked in "
            f"{prefix() / 'python'}); build it with: bash tools/argos.sh --prefix {prefix()}"
        )
    # The fork's plugin loader fails when this is set; it finds its plugins itself.
    os.environ.pop("ARGOS_PLUGIN_PATH", None)
    spec = importlib.util.spec_from_file_location("sim_world.argos._native", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    _module = module
    return module
