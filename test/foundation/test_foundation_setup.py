"""The one-command set-up is idempotent: a second run changes nothing."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _snapshot(prefix: Path) -> dict[str, tuple[int, int]]:
    # Every file the set-up could touch, with size and modification time.
    tree = {}
    for top in ("lib", "share", "bin"):
        for path in (prefix / top).rglob("*"):
            if path.is_file() and "__pycache__" not in path.parts:
                info = path.stat()
                tree[str(path.relative_to(prefix))] = (info.st_size, info.st_mtime_ns)
    return tree


@pytest.mark.skipif(
    not (Path(sys.prefix) / ".swarm-setup").is_dir(),
    reason="runs only from the venv that tools/setup.sh made",
)
def test_second_setup_run_changes_nothing() -> None:
    prefix = Path(sys.prefix)
    first = subprocess.run(
        ["bash", str(ROOT / "tools" / "setup.sh")], capture_output=True, text=True, check=True
    )
    before = _snapshot(prefix)
    second = subprocess.run(
        ["bash", str(ROOT / "tools" / "setup.sh")], capture_output=True, text=True, check=True
    )
    assert _snapshot(prefix) == before
    steps = [line for line in second.stdout.splitlines() if "up to date" in line]
    assert len(steps) == 5, (  # packages, tf2_msgs, swarm_msgs, the project, compiled core
        f"a step redid its work:\n{second.stdout}\n(first run:\n{first.stdout})"
    )
