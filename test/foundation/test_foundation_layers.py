"""The layers (issue 14, docs/architecture.md): who may import whom, read from the source.

Every module's imports are walked with `ast` (nothing is executed):
``swarm_contracts`` imports neither core; the world (`sim_world`) never imports
the robot (`swarm_rl`); the robot core never imports the world; the controller
node (`swarm_rl/ros/`) imports from the world only what `ALLOWED` names, each
with its reason. The old module paths of the contracts (`sim_world.configio`, ...)
are aliases for outside users: the project's own code never imports them.
"""

from __future__ import annotations

import ast
import importlib
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

ROBOT_HARNESSES = ("swarm_rl/ros/", "swarm_rl/experiments/", "swarm_rl/envs/", "swarm_rl/bag/")
"""Parts of `swarm_rl` that run the world next to the robots; the rest is the robot core."""

ALLOWED: dict[tuple[str, str], str] = {
    ("swarm_rl/ros/controller.py", "sim_world.config"): (
        "at start-up, before any arena is heard, the controller checks that its robot ids "
        "fit the arena its --arena names (a typo stops it at once, exit 2); the dt and the "
        "geometry the robot uses come from the arena's announcement (issue 14)"
    ),
    ("swarm_rl/ros/controller.py", "sim_world.capacity"): (
        "the same start-up check of the robot ids (`check_fits`, no compiled kernel)"
    ),
    ("swarm_rl/fixedpoint/trace.py", "sim_world"): (
        "a harness like experiments/: it runs the in-process world to record the firmware "
        "equivalence traces (`python -m swarm_rl.fixedpoint trace`); no controller imports it"
    ),
}
"""Named exceptions to the rules below: (path prefix, imported module) -> why."""

RULES: list[tuple[str, tuple[str, ...], tuple[str, ...], str]] = [
    ("swarm_contracts/", (), ("sim_world", "swarm_rl"), "the contracts import neither core"),
    (
        "swarm_contracts/",
        ("swarm_contracts/ros/",),
        ("swarm_contracts.ros",),
        "the contracts' plain part never needs their ROS part (rclpy)",
    ),
    ("sim_world/", (), ("swarm_rl",), "the world never imports the robot"),
    ("swarm_rl/", ROBOT_HARNESSES, ("sim_world",), "the robot core never imports the world"),
    ("swarm_rl/ros/", (), ("sim_world",), "the controller node never imports the world"),
]
"""(path prefix, except under these prefixes, forbidden modules, the rule in words)."""

MOVED = [f"sim_world.{m}" for m in ("types", "configio", "seeding", "fmath")] + [
    f"sim_world.ros.{m}" for m in ("names", "runtime", "params", "topics", "lifeline", "settings")
]
"""The old paths of the contracts (issue 14): aliases for outside users only."""

PROJECT = ("swarm_contracts", "sim_world", "swarm_rl", "launch_scripts", "bench", "test", "tools")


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
    """Every import that breaks a rule in `RULES` and is not in `ALLOWED`."""
    found = []
    paths = [
        p
        for top in ("swarm_contracts", "sim_world", "swarm_rl")
        for p in root.glob(f"{top}/**/*.py")
    ]
    for path in sorted(paths):
        rel = path.relative_to(root).as_posix()
        for prefix, excepted, forbidden, rule in RULES:
            if not rel.startswith(prefix) or rel.startswith(excepted):
                continue
            for line, name in imported_modules(path, root):
                allowed = any(
                    rel.startswith(where) and _within(name, module) for (where, module) in ALLOWED
                )
                if not allowed and any(_within(name, module) for module in forbidden):
                    found.append(f"{rel}:{line}: imports {name} ({rule})")
    return found


def alias_uses(root: Path = ROOT) -> list[str]:
    """Imports of the old paths of the contracts by the project's own code."""
    aliases = {f"{name.replace('.', '/')}.py" for name in MOVED}
    found = []
    for top in PROJECT:
        for path in sorted((root / top).rglob("*.py")):
            rel = path.relative_to(root).as_posix()
            if rel in aliases or path == Path(__file__).resolve():
                continue  # the aliases themselves, and the tests of them below
            for line, name in imported_modules(path, root):
                if any(_within(name, old) for old in MOVED):
                    found.append(f"{rel}:{line}: imports {name}")
    return found


def test_the_layers_hold() -> None:
    found = violations()
    assert not found, "imports across the layers (docs/architecture.md):\n" + "\n".join(found)


def test_every_exception_is_still_needed() -> None:
    used = set()
    for path in ROOT.glob("swarm_rl/**/*.py"):
        rel = path.relative_to(ROOT).as_posix()
        for _, name in imported_modules(path):
            used |= {key for key in ALLOWED if rel.startswith(key[0]) and _within(name, key[1])}
    assert used == set(ALLOWED), f"exceptions no longer needed: {set(ALLOWED) - used}"


def test_the_project_never_uses_the_old_paths() -> None:
    found = alias_uses()
    assert not found, "import these from swarm_contracts:\n" + "\n".join(found)


@pytest.mark.parametrize("old", MOVED)
def test_the_old_paths_are_the_new_modules(old: str) -> None:
    new = old.replace("sim_world", "swarm_contracts", 1)
    assert importlib.import_module(old) is importlib.import_module(new)


def test_old_names_are_the_same_objects() -> None:
    from sim_world.configio import Config
    from sim_world.types import Observation
    from swarm_contracts.configio import Config as NewConfig
    from swarm_contracts.types import Observation as NewObservation

    assert Observation is NewObservation and Config is NewConfig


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
        ("swarm_rl/ros/controller.py", "from sim_world import config, world\n"),
        ("swarm_rl/fixedpoint/arith.py", "from sim_world import World\n"),
    ],
)
def test_the_check_would_catch_a_forbidden_import(tmp_path: Path, where: str, source: str) -> None:
    path = tmp_path / where
    path.parent.mkdir(parents=True)
    path.write_text(source)
    assert len(violations(tmp_path)) == 1, source


def test_the_check_lets_the_named_exceptions_through(tmp_path: Path) -> None:
    path = tmp_path / "swarm_rl" / "ros" / "controller.py"
    path.parent.mkdir(parents=True)
    path.write_text(
        "from sim_world.config import load_world_config\nfrom sim_world import capacity\n"
    )
    assert violations(tmp_path) == []
    # only there, and only those: the rest of the controller side takes the arena's word
    (path.parent / "brain.py").write_text("from sim_world.config import WorldConfig\n")
    path.write_text("from sim_world import placement\n")
    assert len(violations(tmp_path)) == 2


def _loaded_after(imports: str, modules: tuple[str, ...]) -> list[str]:
    """Which of `modules` a fresh interpreter has loaded after running `imports`."""
    code = f"import sys\n{imports}\nprint(sorted({set(modules)!r} & set(sys.modules)))\n"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    return ast.literal_eval(out.stdout.strip())


def test_the_controller_loads_no_compiled_kernels() -> None:
    # Its dt and arena come from the arena's announcement; its start-up check of
    # the robot ids (sim_world.capacity) needs no numba either.
    imports = "import swarm_rl.ros.controller, swarm_rl.ros.brain"
    assert _loaded_after(imports, ("numba", "pymunk", "sim_world.placement")) == []


def test_the_contracts_and_the_world_package_load_no_compiled_kernels() -> None:
    # sim_world's lazy __getattr__: its types and settings come without numba and pymunk.
    imports = (
        "import sim_world, sim_world.configio, sim_world.types, swarm_contracts.configio, "
        "swarm_contracts.seeding, swarm_contracts.fmath, swarm_contracts.types\n"
        "from sim_world import Observation, load_world_config"
    )
    assert _loaded_after(imports, ("numba", "pymunk")) == []
