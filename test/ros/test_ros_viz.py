"""The shipped RViz config and Foxglove layout: they parse and name only what the run has."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml

from sim_world.ros import viz
from swarm_contracts.ros import names

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "viz"


def _rviz() -> dict[str, Any]:
    return yaml.safe_load((SHIPPED / "swarm.rviz").read_text())


def _layout() -> dict[str, Any]:
    return json.loads((SHIPPED / "foxglove_layout.json").read_text())


def _strings(tree: Any) -> list[str]:
    if isinstance(tree, dict):
        return [s for k, v in tree.items() for s in [k, *_strings(v)] if isinstance(s, str)]
    if isinstance(tree, list):
        return [s for v in tree for s in _strings(v)]
    return [tree] if isinstance(tree, str) else []


def topics_named(tree: Any) -> set[str]:
    """Every topic a config names (a message path ``/a/b.field`` names ``/a/b``)."""
    return {s.split(".")[0] for s in _strings(tree) if s.startswith("/") and " " not in s}


def frames_named(tree: Any) -> set[str]:
    """Every frame a config names (the keys RViz and Foxglove keep frames under)."""
    keys = {"Fixed Frame", "Reference Frame", "followTf", "frameId", "Target Frame"}

    def walk(node: Any) -> list[str]:
        if isinstance(node, dict):
            own = [v for k, v in node.items() if k in keys and isinstance(v, str)]
            return own + [f for v in node.values() for f in walk(v)]
        return [f for v in node for f in walk(v)] if isinstance(node, list) else []

    return set(walk(tree)) - {"<Fixed Frame>"}


def test_the_shipped_files_are_what_the_generator_writes(tmp_path: Path) -> None:
    for path in viz.write(tmp_path):
        assert path.read_text() == (SHIPPED / path.name).read_text(), path.name


def test_rviz_config_parses_with_a_fixed_frame_and_every_robot() -> None:
    config = _rviz()
    manager = config["Visualization Manager"]
    assert manager["Global Options"]["Fixed Frame"] == names.ARENA_FRAME
    classes = [d["Class"] for d in manager["Displays"]]
    assert "rviz_default_plugins/MarkerArray" in classes and "rviz_default_plugins/Grid" in classes
    groups = {d["Name"]: d["Displays"] for d in manager["Displays"] if "Displays" in d}
    assert len(groups["Scans"]) == len(groups["Trails"]) == viz.DEFAULT_ROBOTS
    assert all(d["Class"] == "rviz_default_plugins/LaserScan" for d in groups["Scans"])
    assert all(d["Class"] == "rviz_default_plugins/Odometry" for d in groups["Trails"])


def test_foxglove_layout_parses_and_every_panel_has_a_config() -> None:
    layout = _layout()

    def panels(node: Any) -> list[str]:
        return [node] if isinstance(node, str) else panels(node["first"]) + panels(node["second"])

    assert sorted(panels(layout["layout"])) == sorted(layout["configById"])
    assert layout["configById"]["3D!arena"]["followTf"] == names.ARENA_FRAME


@pytest.mark.ros
@pytest.mark.parametrize("ros_args", [[]], indirect=True)
def test_they_name_only_topics_and_frames_the_run_has(ros_args) -> None:
    from sim_world import load_world_config
    from sim_world.ros.arena import ArenaNode
    from sim_world.ros.markers import FRAME
    from swarm_contracts.ros.settings import load_ros_config

    robots = viz.DEFAULT_ROBOTS
    node = ArenaNode(load_world_config(None, "arena1"), load_ros_config().arena, robots, 0)
    try:
        published = set(node.handshake.published)
        taken = {names.robot_topic(i, names.CMD_VEL) for i in range(robots)}  # realtime
        frames = {FRAME, *(names.frame_id(i) for i in range(robots))}
        frames |= {names.odom_frame(i) for i in range(robots)}
    finally:
        node.destroy_node()
    for config in (_rviz(), _layout()):
        assert topics_named(config) <= published | taken, topics_named(config) - published
        assert frames_named(config) <= frames
    assert {f"/robot_{i}/scan" for i in range(robots)} <= topics_named(_rviz())
    assert names.MARKERS in topics_named(_layout())
