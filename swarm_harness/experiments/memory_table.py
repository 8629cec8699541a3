"""The memory table: learner states and bytes per robot, against real robots' RAM.

The accounting per method and state representation is the robot core's
(`swarm_rl.memory`, from the learners' own table shapes, including the
9^8-state full learners that are counted but never allocated). Next to it,
the bytes measured on the learners of this sweep's runs (each result row
records its learner's arrays), as a cross-check.
"""

from __future__ import annotations

import json

from swarm_rl import memory as core
from swarm_rl import registry

__all__ = ["ROBOT_RAM_BYTES", "fits", "memory_rows"]

ROBOT_RAM_BYTES = core.TABLE_1_RAM
"""RAM of the robots in the paper's Table 1, in bytes."""


def fits(size_bytes: int) -> str:
    """The Table 1 robots whose RAM holds `size_bytes` (comma-separated, or "none")."""
    names = [name for name, ram in ROBOT_RAM_BYTES.items() if size_bytes <= ram]
    return ", ".join(names) if names else "none"


def _variant(method: str, overrides: dict) -> str:
    """Which of the method's declared variants a row's robot overrides ran ('' = none)."""
    for name, settings in registry.get(method).variants.items():
        if all(overrides.get(key) == value for key, value in settings.items()):
            return name
    return ""


def _measured(rows: dict, method: str, state: str) -> str:
    # state "binary" or "extended", a variant after a slash ("binary/fixed")
    base, _, variant = state.partition("/")
    sizes = set()
    for row in rows.values():
        if row["method"] != method:
            continue
        overrides = json.loads(row["robot"] or "{}")
        same_state = overrides.get("method.state", "binary") == base
        if same_state and _variant(method, overrides) == variant:
            sizes.add(row["learner_bytes"])
    return ", ".join(f"{size:,}" for size in sorted(sizes)) if sizes else "–"


def memory_rows(experiment, rows: dict) -> list[dict]:
    """One row per learning method and state representation (empty without runs)."""
    if not rows:
        return []
    table = []
    for entry in core.rows():
        if entry.bytes_here == 0:
            continue
        table.append(
            {
                "Method": registry.label(entry.method)
                + ("" if entry.implemented else " (counted, not run)"),
                "States": entry.state,
                "States stored": f"{entry.states:,}",
                "Bytes here": f"{entry.bytes_here:,}",
                "Measured in runs": _measured(rows, entry.method, entry.state),
                "Bytes compact": f"{entry.bytes_compact:,}",
                "Compact fits in": fits(entry.bytes_compact),
            }
        )
    return table
