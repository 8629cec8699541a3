"""The ROS launch file describes a working run, though launch cannot be installed here.

launch and launch_ros are not on PyPI, so `launch_scripts/swarm.launch.py`
is loaded with small stand-ins for the names it imports; they only record
what the file asks for. Its arguments must be the launcher's options with
the launcher's defaults, its nodes get the launcher's command lines, and the
nodes it describes, started as launch_ros starts a node (its arguments, then
``--ros-args`` with the node name, the namespace, the parameters files and
the parameters), must make a complete run whose bag reads back. What is not
tested is launch itself: that the arena's exit really shuts the launch down
(the file registers the handler; the stand-ins check its target).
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

from swarm_harness.bag.reader import read_run
from swarm_rl.ros.processes import Group, child_environment, executable

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[2]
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
    actions = ("DeclareLaunchArgument", "OpaqueFunction", "RegisterEventHandler", "EmitEvent")
    stand_ins = {
        "launch": {"LaunchDescription": _Entity},
        "launch.actions": dict.fromkeys(actions, _Entity),
        "launch.event_handlers": {"OnProcessExit": _Entity},
        "launch.events": {"Shutdown": _Entity},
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


def _entities(module: types.ModuleType, **given: str) -> tuple[dict[str, str], list[_Entity]]:
    """The declared defaults, and the actions the file returns with `given` arguments."""
    (entities,) = module.generate_launch_description().args
    defaults = {e.args[0]: e.kwargs["default_value"] for e in entities if e.args}
    (function,) = [e.kwargs["function"] for e in entities if "function" in e.kwargs]
    context = types.SimpleNamespace(launch_configurations={**defaults, **given})
    return defaults, function(context)


def _nodes(module: types.ModuleType, **given: str) -> tuple[dict[str, str], list[_Entity]]:
    """The declared defaults, and the nodes the file starts with `given` arguments."""
    defaults, entities = _entities(module, **given)
    return defaults, [e for e in entities if "package" in e.kwargs]


def _argv(node: _Entity) -> list[str]:
    """How launch_ros runs `node`: the executable, its arguments, then the ROS arguments."""
    spec = node.kwargs
    ros = ["-r", f"__node:={spec['name']}"] if spec.get("name") else []
    if spec.get("namespace"):
        ros += ["-r", f"__ns:=/{spec['namespace']}"]
    for parameters in spec.get("parameters", []):
        if isinstance(parameters, str):  # a parameters file
            ros += ["--params-file", parameters]
            continue
        for key, value in parameters.items():
            text = str(value).lower() if isinstance(value, bool) else str(value)
            ros += ["-p", f"{key}:={text}"]
    exe = executable(spec["package"], spec["executable"])
    return [sys.executable, exe, *spec.get("arguments", []), "--ros-args", *ros]


def _launcher() -> types.ModuleType:
    sys.path.insert(0, str(ROOT))
    try:
        from launch_scripts import swarm
    finally:
        sys.path.remove(str(ROOT))
    return swarm


# The launcher's options that are launch arguments under another name, and
# the one that is none (launch never isolates DDS).
RENAMED = {"no_record": "record", "no_standard": "standard"}
NOT_MAPPED = {"allow_network"}


def test_every_launcher_option_is_a_launch_argument_with_its_default(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.chdir(tmp_path)
    swarm = _launcher()
    launcher = vars(swarm._parser().parse_args(["--out", "x"]))
    # the generated --robot.KEY / --world.KEY flags are node parameters: the launch
    # file takes them through params_file
    generated = {name for name in launcher if name.startswith("cfg:")}
    assert "cfg:robot.ucb.exploration" in generated and "cfg:world.pucks.count" in generated
    launcher = {k: v for k, v in launcher.items() if k not in generated}
    # --method left out is modular, as the launch file's default
    assert launcher["method"] is None
    launcher["method"] = "modular"
    defaults, nodes = _nodes(_load(monkeypatch))
    options = {RENAMED.get(k, k) for k in launcher} - NOT_MAPPED
    assert set(defaults) == options | {"params_file"}
    for name, value in launcher.items():
        if name in NOT_MAPPED or name == "out":
            continue
        declared = defaults[RENAMED.get(name, name)]
        if name in RENAMED:  # a flag that turns something off
            assert declared == str(not value).lower(), name
        elif isinstance(value, bool):
            assert declared == str(value).lower(), name
        elif isinstance(value, int | float):
            assert float(declared) == value, name
        else:
            assert declared == (value or ""), name
    kinds = [n.kwargs["executable"] for n in nodes]
    assert kinds == ["recorder"] + ["controller"] * launcher["robots"] + ["arena"]
    # with a recorder the arena must wait for it, or the bag may miss the first ticks
    assert nodes[-1].kwargs["parameters"][-1]["arena.recorders"] == 1
    # a timestamped run directory by default, so a second launch never collides
    (made,) = (tmp_path / "runs").iterdir()
    assert made.name.startswith("launch-20") and len(made.name) == len("launch-20261216-223500")


def test_the_launch_shuts_down_when_the_arena_finishes(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    _, entities = _entities(_load(monkeypatch), out=str(tmp_path))
    (handler,) = [e for e in entities if e.args and "target_action" in e.args[0].kwargs]
    exit_handler = handler.args[0].kwargs
    assert exit_handler["target_action"].kwargs["executable"] == "arena"
    (emit,) = exit_handler["on_exit"]
    assert "reason" in emit.kwargs["event"].kwargs


def _split(argv: list[str]) -> tuple[str, list[str], dict[str, str]]:
    """(executable name, its own arguments, -p parameters) of a node command line."""
    own, ros = argv[2:], []
    if "--ros-args" in own:
        at = own.index("--ros-args")
        own, ros = own[:at], own[at + 1 :]
    params = {}
    for flag, value in zip(ros[::2], ros[1::2], strict=True):
        if flag == "-p":
            key, _, text = value.partition(":=")
            params[key] = text
    return Path(argv[1]).name, own, params


@pytest.mark.parametrize(
    "options",
    [
        {},
        {
            "hosted": True,
            "mode": "realtime",
            "learning": "off",
            "reward": "omega",
            "arithmetic": "fixed",
        },
        {"per_process": 2, "robots": 5, "no_record": True, "no_standard": True},
        {"bag_time": "receive", "policy_out": "p_{robot}.npz", "startup_timeout": 30.0},
    ],
)
def test_its_nodes_get_the_launchers_command_lines(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, options: dict[str, Any]
) -> None:
    swarm = _launcher()
    argv = ["--out", str(tmp_path), "--robots", "4"]
    given = {"out": str(tmp_path), "robots": "4"}
    for name, value in options.items():
        flag = "--" + name.replace("_", "-")
        if value is True:
            argv.append(flag)
            given[RENAMED.get(name, name)] = "false" if name in RENAMED else "true"
        else:
            argv += [flag, str(value)]
            given[name] = str(value)
    plan = swarm.commands(swarm._parser().parse_args(argv))
    _, nodes = _nodes(_load(monkeypatch), **given)
    launched = [_split(_argv(node)) for node in nodes]
    expected = [_split(command) for command in plan.values()]
    # a single robot's controller takes its id from its namespace, not --robots
    for (_, own, _), node in zip(launched, nodes, strict=True):
        if node.kwargs.get("namespace"):
            own += ["--robots", node.kwargs["namespace"].removeprefix("robot_")]
    assert launched == expected


def test_the_nodes_it_describes_make_a_complete_recorded_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("ROS_DOMAIN_ID", "61")  # apart from the other tests' lingering writers
    params = tmp_path / "params.yaml"
    params.write_text("/**:\n  ros__parameters:\n    world.pucks.count: 7\n")
    out = tmp_path / "run"
    _, nodes = _nodes(_load(monkeypatch), robots="3", duration="5", seed="2", out=str(out),
                      params_file=str(params), hosted="true")  # fmt: skip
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
    run = read_run(out / "bag", robots=3)
    assert not np.isnan(run.pose).any()
    for robot in range(3):
        np.testing.assert_array_equal(run.command_ticks[robot], np.arange(50))
    assert run.pucks and all(len(pucks) == 7 for _, pucks in run.pucks)  # the params file
    assert (out / "arena_summary.json").is_file()
