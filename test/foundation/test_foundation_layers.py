"""The layers (issues 14, 26; docs/architecture.md): who may import whom, read from the source.

Every module's imports are walked with `ast` (nothing is executed):
``swarm_contracts`` imports neither core nor the harnesses; the world
(`sim_world`) never imports the robot (`swarm_rl`); the robot, its controller
node included, never imports the world; neither core imports the harnesses
(`swarm_harness`), which compose the two. No module is excepted: the controller
node takes everything it knows of the world (dt, geometry, robot ids) from the
arena's announcement. `sim_world` keeps no alias modules for the contracts' old
paths.
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

RULES: list[tuple[str, tuple[str, ...], tuple[str, ...], str]] = [
    (
        "swarm_contracts/",
        (),
        ("sim_world", "swarm_rl", "swarm_harness"),
        "the contracts import neither core nor the harnesses",
    ),
    (
        "swarm_contracts/",
        ("swarm_contracts/ros/",),
        ("swarm_contracts.ros",),
        "the contracts' plain part never needs their ROS part (rclpy)",
    ),
    ("sim_world/", (), ("swarm_rl", "swarm_harness"), "the world never imports the robot"),
    ("swarm_rl/", (), ("sim_world", "swarm_harness"), "the robot never imports the world"),
    ("swarm_harness/", (), ("rclpy",), "the harnesses run in-process, without DDS"),
]
"""(path prefix, except under these prefixes, forbidden modules, the rule in words)."""

PACKAGES = ("swarm_contracts", "sim_world", "swarm_rl", "swarm_harness")


def imported_modules(path: Path, root: Path = ROOT) -> Iterator[tuple[int, str]]:
    """(line, dotted name) of everything `path` imports; ``from a import b`` gives ``a.b``."""
    package = list(path.relative_to(root).parts[:-1])  # what a relative import starts from
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            module = ".".join([*base, *([node.module] if node.module else [])])
            for alias in node.names:
                yield node.lineno, f"{module}.{alias.name}" if alias.name != "*" else module


def _within(name: str, module: str) -> bool:
    return name == module or name.startswith(module + ".")


def violations(root: Path = ROOT) -> list[str]:
    """Every import that breaks a rule in `RULES`."""
    found = []
    paths = [p for top in PACKAGES for p in root.glob(f"{top}/**/*.py")]
    for path in sorted(paths):
        rel = path.relative_to(root).as_posix()
        for prefix, excepted, forbidden, rule in RULES:
            if not rel.startswith(prefix) or rel.startswith(excepted):
                continue
            for line, name in imported_modules(path, root):
                if any(_within(name, module) for module in forbidden):
                    found.append(f"{rel}:{line}: imports {name} ({rule})")
    return found


def test_the_layers_hold() -> None:
    found = violations()
    assert not found, "imports across the layers (docs/architecture.md):\n" + "\n".join(found)


def test_the_world_keeps_no_alias_modules() -> None:
    # issue 26: the contracts' old paths (sim_world.types, sim_world.ros.topics, ...) are gone
    aliases = [
        path.relative_to(ROOT).as_posix()
        for path in sorted(ROOT.glob("sim_world/**/*.py"))
        if "sys.modules[__name__]" in path.read_text()
    ]
    assert aliases == []


@pytest.mark.parametrize(
    ("where", "source"),
    [
        ("swarm_contracts/types.py", "from sim_world.world import World\n"),
        ("swarm_contracts/ros/topics.py", "import swarm_rl.robot\n"),
        ("swarm_contracts/seeding.py", "from swarm_contracts.ros import topics\n"),
        ("sim_world/world.py", "from swarm_rl import RobotBatch\n"),
        ("swarm_rl/robot.py", "from sim_world import World\n"),
        ("swarm_rl/learners/x.py", "from sim_world.config import WorldConfig\n"),
        ("swarm_rl/ros/controller.py", "from sim_world.world import World\n"),
        ("swarm_rl/ros/controller.py", "from sim_world.capacity import check_fits\n"),
        ("swarm_rl/fixedpoint/arith.py", "from sim_world import World\n"),
        ("swarm_rl/robot.py", "from swarm_harness.experiments import protocol\n"),
        ("swarm_rl/ros/recorder.py", "import swarm_harness.bag.reader\n"),
        ("sim_world/ros/arena.py", "from swarm_harness import envs\n"),
        ("swarm_contracts/provenance.py", "import swarm_harness\n"),
        ("swarm_harness/bag/reader.py", "import rclpy\n"),
    ],
)
def test_the_check_would_catch_a_forbidden_import(tmp_path: Path, where: str, source: str) -> None:
    path = tmp_path / where
    path.parent.mkdir(parents=True)
    path.write_text(source)
    assert len(violations(tmp_path)) == 1, source


def test_the_controller_has_no_exception_left(tmp_path: Path) -> None:
    # issue 26: its start-up check of the robot ids against world.yaml (sim_world.config,
    # sim_world.capacity) gave way to the arena's announced robot ids
    path = tmp_path / "swarm_rl" / "ros" / "controller.py"
    path.parent.mkdir(parents=True)
    path.write_text(
        "from sim_world.config import load_world_config\nfrom sim_world import capacity\n"
    )
    assert len(violations(tmp_path)) == 2


def _loaded_after(imports: str, modules: tuple[str, ...]) -> list[str]:
    """Which of `modules` a fresh interpreter has loaded after running `imports`."""
    code = f"import sys\n{imports}\nprint(sorted({set(modules)!r} & set(sys.modules)))\n"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    return ast.literal_eval(out.stdout.strip())


def test_the_controller_loads_no_compiled_kernels_and_no_world() -> None:
    # Its dt, arena and robot ids come from the arena's announcement.
    imports = "import swarm_rl.ros.controller, swarm_rl.ros.brain"
    assert _loaded_after(imports, ("numba", "pymunk", "sim_world")) == []


def test_the_contracts_and_the_world_package_load_no_compiled_kernels() -> None:
    # sim_world's lazy __getattr__: its types and settings come without numba and pymunk.
    imports = (
        "import sim_world, swarm_contracts.configio, "
        "swarm_contracts.seeding, swarm_contracts.fmath, swarm_contracts.types\n"
        "from sim_world import Observation, load_world_config"
    )
    assert _loaded_after(imports, ("numba", "pymunk")) == []
