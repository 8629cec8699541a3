"""Where a result row comes from: the code version and a hash of the model's settings.

`code_version` is the git commit of the checkout the code runs from, with
``+dirty.<hash of the diff>`` when its sources differ from that commit (so
two different uncommitted edits are two versions); outside a git checkout,
the installed package's version (``swarm_rl <version>``). `settings_hash` is
a hash of a run's resolved world and robot configurations, so a row says
which model made it even after a default changed.

A sweep resumed into a store whose rows carry another code version (or none:
stores written before this column) would mix two versions of the model; it
is refused unless asked for (`--allow-mixed-versions`). Two commits whose
sources are the same (one only added results or docs) are one version.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
from collections.abc import Iterable
from functools import cache
from importlib import metadata
from pathlib import Path

from swarm_contracts.configio import ConfigError

__all__ = [
    "MixedVersionsError",
    "check_versions",
    "code_version",
    "same_sources",
    "settings_hash",
    "settings_hash_of",
]

SOURCES = ("swarm_contracts", "sim_world", "swarm_rl", "swarm_harness", "config", "setup.py")
"""The paths whose uncommitted changes make a checkout dirty (not results, not docs)."""
ROOT = Path(__file__).resolve().parents[1]


class MixedVersionsError(ConfigError):
    """Resuming would mix results of two code versions."""


def _git(*args: str) -> str | None:
    try:
        done = subprocess.run(
            ["git", "-C", str(ROOT), *args], capture_output=True, text=True, timeout=30
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout if done.returncode == 0 else None


@cache
def code_version() -> str:
    """The running code's version: ``<commit>[+dirty.<diff hash>]`` or the package's."""
    commit = _git("rev-parse", "HEAD")
    if commit:
        diff = _git("diff", "HEAD", "--", *SOURCES) or ""
        untracked = _git("ls-files", "--others", "--exclude-standard", "--", *SOURCES) or ""
        if diff or untracked:
            digest = hashlib.sha256((diff + untracked).encode()).hexdigest()[:12]
            return f"{commit.strip()[:12]}+dirty.{digest}"
        return commit.strip()[:12]
    try:
        return f"swarm_rl {metadata.version('swarm_rl')}"
    except metadata.PackageNotFoundError:
        return "unknown"


def settings_hash(world: object, robot: object) -> str:
    """A 16-hex-digit hash of a resolved world and robot configuration (pydantic models)."""
    return settings_hash_of(world.model_dump(mode="json"), robot.model_dump(mode="json"))


def settings_hash_of(world: dict, robot: dict) -> str:
    """`settings_hash` of the configurations' JSON dumps (as the ROS handshake carries them)."""
    text = json.dumps({"world": world, "robot": robot}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _sources(version: str) -> str | None:
    """The source trees (`SOURCES`) of a clean commit version, or None if unknown."""
    if "+" in version or " " in version:
        return None
    return _git("ls-tree", version, "--", *SOURCES) or None


def same_sources(a: str, b: str) -> bool:
    """Whether two code versions have the same sources: equal, or two commits whose
    `SOURCES` trees are equal (a commit of results or docs changes no model)."""
    if a == b:
        return True
    trees = _sources(a), _sources(b)
    return trees[0] is not None and trees[0] == trees[1]


def check_versions(stored: Iterable[str | None], current: str, where: str) -> None:
    """Refuse (`MixedVersionsError`) when `stored` versions include one whose sources
    differ from `current`'s (rows without a version count as different)."""
    distinct = set(stored)
    others = sorted(v or "unrecorded" for v in distinct if not v or not same_sources(v, current))
    if others:
        raise MixedVersionsError(
            f"{where}: holds rows of code version {', '.join(others)}, this code is {current}; "
            "resuming would mix versions of the model (use a new --out, or "
            "--allow-mixed-versions to add to it anyway)"
        )
