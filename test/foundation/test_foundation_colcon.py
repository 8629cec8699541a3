"""The build a real ROS 2 install does: colcon builds both packages of the repository.

colcon does not look below a folder that is itself a package, so the README
names both paths; this runs exactly that command (with colcon from PyPI and
the venv's ROS wheels standing in for /opt/ros) on a copy of the sources.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_colcon_builds_the_interface_and_python_packages(tmp_path: Path) -> None:
    source = tmp_path / "src" / "swarm_rl"
    shutil.copytree(
        ROOT,
        source,
        ignore=shutil.ignore_patterns(".venv", "build", ".git", "__pycache__", "*.egg-info"),
    )
    env = dict(os.environ, AMENT_PREFIX_PATH=sys.prefix, CMAKE_PREFIX_PATH=sys.prefix)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env['PATH']}"
    result = subprocess.run(
        [
            str(Path(sys.executable).parent / "colcon"),
            "build",
            "--paths",
            "src/swarm_rl",
            "src/swarm_rl/msg_defs",
            "--cmake-args",
            f"-DPython3_EXECUTABLE={sys.executable}",
            "-DBUILD_TESTING=OFF",
        ],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert "Finished <<< swarm_msgs" in result.stdout
    assert "Finished <<< swarm_rl" in result.stdout
    install = tmp_path / "install"
    index = install / "swarm_rl" / "share" / "ament_index" / "resource_index" / "packages"
    assert {"sim_world", "swarm_rl"} <= {p.name for p in index.iterdir()}
    contracts = (install / "swarm_rl" / "lib").glob("python*/site-packages/swarm_contracts")
    assert {"configio.py", "ros"} <= {p.name for d in contracts for p in d.iterdir()}
    assert (install / "swarm_msgs" / "share" / "swarm_msgs" / "msg" / "RobotCommand.msg").is_file()
    generated = list((install / "swarm_msgs" / "lib").rglob("_robot_command.py"))
    assert generated, "no Python code generated for swarm_msgs"
    for package in ("sim_world", "swarm_rl"):
        shipped = sorted(p.name for p in (ROOT / "resource" / "lib" / package).glob("*"))
        installed = install / "swarm_rl" / "lib" / package
        for name in shipped:
            assert os.access(installed / name, os.X_OK), f"{package}/{name} not installed"
