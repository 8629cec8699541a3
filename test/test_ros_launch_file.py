"""The ROS launch file describes a working run, though launch cannot be installed here.

launch and launch_ros are not on PyPI, so `launch_scripts/swarm.launch.py`
is loaded with small stand-ins for the five names it imports; they only
record what the file asks for. The nodes it describes are then started as
launch_ros starts a node (its arguments, then ``--ros-args`` with the node
name, the namespace and the parameters) and must make a complete run whose
bag reads back. What is not tested is launch itself.
"""

from __future__ import annotations

import importlib.util
import sys
import time
import types
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from swarm_rl.bag.reader import read_run
from swarm_rl.ros.processes import Group, child_environment, executable

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parent.parent
LAUNCH_FILE = ROOT / "launch_scripts" / "swarm.launch.py"


class _Entity:
    """Stands in for a launch action or description: keeps what it was given."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.args, self.kwargs = args, kwargs


class _LaunchConfiguration:
    def __init__(self, name: str) -> None:
        self.name = name

    def perform(self, context: Any) -> str:
        return context.launch_configurations[self.name]


def _load(monkeypatch: pytest.MonkeyPatch) -> types.ModuleType:
    stand_ins = {
        "launch": {"LaunchDescription": _Entity},
        "launch.actions": {"DeclareLaunchArgument": _Entity, "OpaqueFunction": _Entity},
        "launch.substitutions": {"LaunchConfiguration": _LaunchConfiguration},
        "launch_ros": {},
        "launch_ros.actions": {"Node": _Entity},
    }
    for name, members in stand_ins.items():
        module = types.ModuleType(name)
        for member, value in members.items():
            setattr(module, member, value)
        monkeypatch.setitem(sys.modules, name, module)
    spec = importlib.util.spec_from_file_location("swarm_launch", LAUNCH_FILE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _nodes(module: types.ModuleType, **given: str) -> tuple[dict[str, str], list[_Entity]]:
    """The declared defaults, and the nodes the file starts with `given` arguments."""
    (entities,) = module.generate_launch_description().args
    defaults = {e.args[0]: e.kwargs["default_value"] for e in entities if e.args}
    (function,) = [e.kwargs["function"] for e in entities if "function" in e.kwargs]
    context = types.SimpleNamespace(launch_configurations={**defaults, **given})
    return defaults, function(context)


def _argv(node: _Entity) -> list[str]:
    """How launch_ros runs `node`: the executable, its arguments, then the ROS arguments."""
    spec = node.kwargs
    ros = ["-r", f"__node:={spec['name']}"]
    if spec.get("namespace"):
        ros += ["-r", f"__ns:=/{spec['namespace']}"]
    for parameters in spec.get("parameters", []):
        ros += [a for key, value in parameters.items() for a in ("-p", f"{key}:={value}")]
    exe = executable(spec["package"], spec["executable"])
    return [sys.executable, exe, *spec.get("arguments", []), "--ros-args", *ros]


def test_the_launch_files_defaults_are_the_launchers(monkeypatch: pytest.MonkeyPatch) -> None:
    sys.path.insert(0, str(ROOT))
    try:
        from launch_scripts import swarm
    finally:
        sys.path.remove(str(ROOT))
    launcher = swarm._parser().parse_args(["--out", "x"])
    defaults, nodes = _nodes(_load(monkeypatch))
    assert int(defaults["robots"]) == launcher.robots
    assert float(defaults["duration"]) == launcher.duration
    assert int(defaults["seed"]) == launcher.seed
    assert (defaults["method"], defaults["arena"]) == (launcher.method, launcher.arena)
    kinds = [n.kwargs["executable"] for n in nodes]
    assert kinds == ["recorder", "arena"] + ["controller"] * launcher.robots
    # with a recorder the arena must wait for it, or the bag may miss the first ticks
    assert {"arena.recorders": 1} in nodes[1].kwargs["parameters"]


def test_the_nodes_it_describes_make_a_complete_recorded_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("ROS_DOMAIN_ID", "61")  # apart from the other tests' lingering writers
    bag = tmp_path / "bag"
    _, nodes = _nodes(_load(monkeypatch), robots="3", duration="5", seed="2", out=str(bag))
    group = Group(tmp_path, child_environment())
    try:
        for i, node in enumerate(nodes):
            group.start(f"{i}_{node.kwargs['executable']}", _argv(node))
        arena = next(name for name in group.procs if name.endswith("_arena"))
        deadline = time.monotonic() + 120
        while (codes := group.exit_codes())[arena] is None:
            failed = {name: code for name, code in codes.items() if code not in (None, 0)}
            assert not failed, {name: (tmp_path / f"{name}.log").read_text() for name in failed}
            assert time.monotonic() < deadline, "the run did not end within 120 s"
            time.sleep(0.1)
        assert codes[arena] == 0, (tmp_path / f"{arena}.log").read_text()
    finally:
        group.stop_all(10.0)
    assert all(code == 0 for code in group.exit_codes().values()), group.exit_codes()
    run = read_run(bag, robots=3)
    assert not np.isnan(run.pose).any()
    for robot in range(3):
        np.testing.assert_array_equal(run.command_ticks[robot], np.arange(50))
