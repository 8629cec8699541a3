"""The argos world backend: ARGoS3 with the Krembot plugin behind the World contract.

`ArgosWorld` and `ArgosWorldBatch` (sim_world/argos/world.py) are imported on
first use; they need the compiled extension that ``tools/argos.sh`` builds
(`native.available()` says whether it is there; using them without it raises
`ArgosUnavailableError` with the command that builds it).
"""

import importlib

from sim_world.argos.native import ArgosUnavailableError, available

_LAZY = {"ArgosWorld": "world", "ArgosWorldBatch": "world"}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        value = getattr(importlib.import_module(f"sim_world.argos.{_LAZY[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'sim_world.argos' has no attribute {name!r}")


__all__ = ["ArgosUnavailableError", "ArgosWorld", "ArgosWorldBatch", "available"]
