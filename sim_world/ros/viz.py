"""Viewer set-ups for a swarm run: an RViz config and a Foxglove layout, made from the names.

``python -m sim_world.ros.viz --robots 16 --out viz/`` writes ``swarm.rviz``
and ``foxglove_layout.json`` for N robots; the shipped ones in ``viz/`` are
for the launcher's default of 16 (a test checks they are what this writes,
and that they name only topics and frames the run has).

Both show the arena from above in the fixed frame ``arena``: walls, bases,
pucks and robots (coloured by LED state) from ``/world/markers``, every
robot's scan (``robot_<i>/scan``), its trail (the last poses of
``robot_<i>/odom``) and its frames (``/tf``); Foxglove adds a plot of the
pucks delivered (``/world/events.delivered_total``), the diagnostics and a
teleop panel on ``/robot_0/cmd_vel`` (real-time mode). No rclpy here.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import yaml

from sim_world.config import load_world_config
from swarm_contracts.ros import names

DEFAULT_ROBOTS = 16  # the launcher's default
SIDE = load_world_config().arena.side
"""The default arena's side, m: config/world.yaml's, the one definition (all arenas share it)."""
TRAIL = 100  # poses kept per robot trail (10 simulated s at 10 Hz)


def _qos(depth: int, reliable: bool, latched: bool = False) -> dict[str, Any]:
    return {
        "Depth": depth,
        "Durability Policy": "Transient Local" if latched else "Volatile",
        "History Policy": "Keep Last",
        "Reliability Policy": "Reliable" if reliable else "Best Effort",
    }


def _hue(robot: int) -> str:
    """An RViz colour "r; g; b" spread around the colour wheel, robot by robot."""
    import colorsys

    r, g, b = colorsys.hsv_to_rgb((robot * 0.618034) % 1.0, 0.75, 1.0)
    return f"{round(r * 255)}; {round(g * 255)}; {round(b * 255)}"


def rviz_config(robots: int = DEFAULT_ROBOTS, side: float = SIDE) -> dict[str, Any]:
    """The RViz 2 config (a YAML mapping) for `robots` robots in an arena of `side` m."""
    scans = [
        {
            "Class": "rviz_default_plugins/LaserScan",
            "Name": f"robot_{i} scan",
            "Enabled": True,
            "Topic": {"Value": names.namespace(i) + "/" + names.SCAN, **_qos(5, False)},
            "Style": "Spheres",
            "Size (m)": 0.012,
            "Color Transformer": "FlatColor",
            "Color": _hue(i),
            "Decay Time": 0,
        }
        for i in range(robots)
    ]
    trails = [
        {
            "Class": "rviz_default_plugins/Odometry",
            "Name": f"robot_{i} trail",
            "Enabled": True,
            "Topic": {"Value": names.namespace(i) + "/" + names.ODOM, **_qos(5, False)},
            "Keep": TRAIL,
            "Position Tolerance": 0.01,
            "Angle Tolerance": 0.5,
            "Shape": {"Value": "Axes", "Axes Length": 0.02, "Axes Radius": 0.002},
            "Covariance": {"Value": False},
        }
        for i in range(robots)
    ]
    centre = side / 2
    displays = [
        {
            "Class": "rviz_default_plugins/Grid",
            "Name": "Grid (0.1 m)",
            "Enabled": True,
            "Reference Frame": names.ARENA_FRAME,
            "Cell Size": 0.1,
            "Plane Cell Count": int(side / 0.1) + 1,
            "Offset": {"X": centre, "Y": centre, "Z": 0},
        },
        {
            "Class": "rviz_default_plugins/MarkerArray",
            "Name": "Arena: walls, bases, pucks, robots",
            "Enabled": True,
            "Topic": {"Value": names.MARKERS, **_qos(1, True, latched=True)},
        },
        {"Class": "rviz_common/Group", "Name": "Scans", "Enabled": True, "Displays": scans},
        {"Class": "rviz_common/Group", "Name": "Trails", "Enabled": True, "Displays": trails},
        {
            "Class": "rviz_default_plugins/TF",
            "Name": "TF",
            "Enabled": False,  # 2N + 1 frames: on demand
            "Show Names": False,
            "Marker Scale": 0.05,
        },
    ]
    return {
        "Panels": [{"Class": "rviz_common/Displays", "Name": "Displays"}],
        "Visualization Manager": {
            "Class": "",
            "Displays": displays,
            "Enabled": True,
            "Global Options": {
                "Background Color": "48; 48; 48",
                "Fixed Frame": names.ARENA_FRAME,
                "Frame Rate": 30,
            },
            "Name": "root",
            "Tools": [{"Class": "rviz_default_plugins/MoveCamera"}],
            "Views": {
                "Current": {
                    "Class": "rviz_default_plugins/TopDownOrtho",
                    "Name": "Current View",
                    "Target Frame": "<Fixed Frame>",
                    "X": centre,
                    "Y": centre,
                    "Scale": 600,
                    "Angle": 0,
                },
                "Saved": None,
            },
        },
        "Window Geometry": {"Height": 900, "Width": 1400},
    }


def foxglove_layout(robots: int = DEFAULT_ROBOTS, side: float = SIDE) -> dict[str, Any]:
    """The Foxglove layout (JSON, as "Import layout" takes it) for `robots` robots."""
    centre = side / 2
    topics: dict[str, Any] = {names.MARKERS: {"visible": True}}
    for i in range(robots):
        ns = names.namespace(i)
        topics[f"{ns}/{names.SCAN}"] = {"visible": True, "pointSize": 5, "colorMode": "flat",
                                        "flatColor": "#ffffffaa"}  # fmt: skip
        topics[f"{ns}/{names.ODOM}"] = {"visible": True, "type": "arrow", "arrowScale": [0.03,
                                        0.006, 0.006], "historySize": TRAIL}  # fmt: skip
    three_d = {
        "followTf": names.ARENA_FRAME,
        "followMode": "follow-none",
        "cameraState": {
            "perspective": False,
            "distance": 2.0,
            "phi": 0,
            "thetaOffset": 90,
            "targetOffset": [centre, centre, 0],
            "target": [0, 0, 0],
            "targetOrientation": [0, 0, 0, 1],
            "fovy": 45,
            "near": 0.01,
            "far": 100,
        },
        "scene": {"transforms": {"showLabel": False, "axisScale": 0.3}},
        "transforms": {},
        "topics": topics,
        "layers": {
            "grid": {
                "layerId": "foxglove.Grid",
                "visible": True,
                "frameId": names.ARENA_FRAME,
                "size": round(side, 4),
                "divisions": int(side / 0.1),
                "position": [centre, centre, 0],
                "rotation": [0, 0, 0],
                "color": "#248eff40",
            }
        },
        "imageMode": {},
    }
    plot = {
        "paths": [
            {
                "value": f"{names.EVENTS}.delivered_total",
                "enabled": True,
                "timestampMethod": "headerStamp",
                "label": "pucks delivered",
            }
        ],
        "showLegend": True,
        "legendDisplay": "floating",
        "xAxisVal": "timestamp",
        "showXAxisLabels": True,
        "showYAxisLabels": True,
        "followingViewWidth": 0,
        "title": "pucks delivered over simulated time",
    }
    teleop = {
        "topic": f"{names.namespace(0)}/{names.CMD_VEL}",
        "publishRate": 10,
        "upButton": {"field": "linear-x", "value": 0.1},
        "downButton": {"field": "linear-x", "value": -0.1},
        "leftButton": {"field": "angular-z", "value": 1.0},
        "rightButton": {"field": "angular-z", "value": -1.0},
    }
    return {
        "configById": {
            "3D!arena": three_d,
            "Plot!pucks": plot,
            "DiagnosticSummary!arena": {
                "topicToRender": names.DIAGNOSTICS,
                "pinnedIds": [],
                "hardwareIdFilter": "",
                "sortByLevel": True,
            },
            "RawMessages!status": {
                "topicPath": f"{names.STATUS}.data",
                "diffEnabled": False,
                "diffMethod": "custom",
                "diffTopicPath": "",
                "showFullMessageForDiff": False,
            },
            "Teleop!robot_0": teleop,
        },
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1.0},
        "layout": {
            "direction": "row",
            "first": "3D!arena",
            "second": {
                "direction": "column",
                "first": "Plot!pucks",
                "second": {
                    "direction": "column",
                    "first": "DiagnosticSummary!arena",
                    "second": {
                        "direction": "row",
                        "first": "RawMessages!status",
                        "second": "Teleop!robot_0",
                    },
                },
            },
            "splitPercentage": 62,
        },
    }


def write(out: Path, robots: int = DEFAULT_ROBOTS, side: float = SIDE) -> list[Path]:
    """Write ``swarm.rviz`` and ``foxglove_layout.json`` into folder `out`; their paths."""
    out.mkdir(parents=True, exist_ok=True)
    rviz, layout = out / "swarm.rviz", out / "foxglove_layout.json"
    header = (f"# RViz 2 config for a swarm run of {robots} robots (python -m sim_world.ros.viz)."
              "\n# rviz2 -d swarm.rviz --ros-args -p use_sim_time:=true\n")  # fmt: skip
    rviz.write_text(header + yaml.safe_dump(rviz_config(robots, side), sort_keys=False))
    layout.write_text(json.dumps(foxglove_layout(robots, side), indent=2) + "\n")
    return [rviz, layout]


def main(args: list[str] | None = None) -> None:
    """``python -m sim_world.ros.viz --robots N --out DIR``."""
    parser = argparse.ArgumentParser(prog="python -m sim_world.ros.viz", description=__doc__)
    parser.add_argument("--robots", type=int, default=DEFAULT_ROBOTS, help="robots (16)")
    parser.add_argument("--side", type=float, default=SIDE, help="arena side, m")
    parser.add_argument("--out", type=Path, default=Path("viz"), help="folder (viz/)")
    options = parser.parse_args(args)
    if options.robots < 1:
        parser.error(f"--robots {options.robots}: need at least 1")
    for path in write(options.out, options.robots, options.side):
        print(path)


if __name__ == "__main__":
    main()
