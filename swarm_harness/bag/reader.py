"""A recorded swarm run, read from its rosbag2 bag into arrays.

Reads with `rosbags.highlevel.AnyReader`, which decodes every message from
the definitions stored in the bag itself, so no ROS installation is needed
to inspect a run. Everything is keyed by the simulated tick the messages
carry, not by log times (simulated or receive times, see
`swarm_rl.ros.recorder`).
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.highlevel import AnyReader

from swarm_contracts.ros import names as topics


class BagError(ValueError):
    """The path is not a readable bag of a swarm run; the message says why."""


def bag_path(path: str | Path) -> Path:
    """The bag directory of `path`: a bag directory itself, or a run directory holding ``bag/``."""
    path = Path(path)
    for candidate in (path, path / "bag"):
        if (candidate / "metadata.yaml").is_file() or list(candidate.glob("*.mcap")):
            return candidate
    raise BagError(f"{path}: no rosbag2 bag here (no metadata.yaml or .mcap, nor in {path}/bag)")


@dataclass
class Decisions:
    """One robot's decision records, arrays (S,) in stage order."""

    tick: np.ndarray
    stage: np.ndarray
    action: np.ndarray
    votes: np.ndarray
    """(S, 8) per-sensor votes (modular), or (S, 0)."""
    sensor_state: np.ndarray
    """(S, 8) each sensor learner's state (0 = clear)."""
    previous_valid: np.ndarray
    previous_reward: np.ndarray
    previous_collision_time: np.ndarray
    """C of the previous stage, s."""
    previous_productive_time: np.ndarray
    """P of the previous stage, s."""


@dataclass
class Run:
    """What a bag holds, decoded.

    `pose` is ``(T, N, 3)`` (x m, y m, theta rad) for ticks ``ticks[0] ..``,
    NaN where a robot's observation is missing; `delivered_total` ``(T,)`` the
    pucks delivered by the end of each tick (NaN where the events are missing).
    """

    path: Path
    counts: dict[str, int]
    types: dict[str, str]
    wall_duration: float
    """Wall seconds between the first and the last message's receive time."""
    robots: int
    ticks: np.ndarray
    dt: float
    pose: np.ndarray
    carrying: np.ndarray
    delivered_total: np.ndarray
    deliveries: list[tuple[int, int]] = field(default_factory=list)
    """(tick, robot) of every delivery."""
    decisions: dict[int, Decisions] = field(default_factory=dict)
    status: dict[str, Any] = field(default_factory=dict)
    """The last /world/status (the arena's counters)."""
    command_ticks: dict[int, np.ndarray] = field(default_factory=dict)
    """Per robot, the ticks its commands carried, in arrival order."""
    side: float = 0.0
    """The arena's side, m (from /world/markers; 0 when none was recorded)."""
    bases: list[tuple[float, float, float]] = field(default_factory=list)
    """The bases as (x, y, radius), m."""
    pucks: list[tuple[float, np.ndarray]] = field(default_factory=list)
    """(simulated time s, pucks (M, 2) m) from each /world/markers message."""

    @property
    def sim_duration(self) -> float:
        """Simulated seconds covered by the observations."""
        return float(len(self.ticks) * self.dt) if len(self.ticks) else 0.0


class _Collect:
    """Accumulates decoded messages; `run` turns them into a `Run`."""

    def __init__(self) -> None:
        self.obs: dict[tuple[int, int], tuple[float, float, float, bool]] = {}
        self.times: dict[int, float] = {}
        self.events: dict[int, int] = {}
        self.deliveries: list[tuple[int, int]] = []
        self.decisions: dict[int, list[Any]] = {}
        self.commands: dict[int, list[int]] = {}
        self.status: dict[str, Any] = {}
        self.side = 0.0
        self.bases: list[tuple[float, float, float]] = []
        self.pucks: list[tuple[float, np.ndarray]] = []

    def _markers(self, msg: Any) -> None:
        pucks, time = [], None
        for marker in msg.markers:
            time = marker.header.stamp.sec + marker.header.stamp.nanosec * 1e-9
            if marker.ns == "walls" and not self.side:
                self.side = max(p.x for p in marker.points)
            elif marker.ns == "bases" and len(self.bases) <= marker.id:
                p = marker.pose.position
                self.bases.append((p.x, p.y, marker.scale.x / 2))
            elif marker.ns == "pucks":
                pucks.append((marker.pose.position.x, marker.pose.position.y))
        if time is not None:
            self.pucks.append((time, np.array(pucks).reshape(-1, 2)))

    def add(self, topic: str, msg: Any) -> None:
        if topic == topics.EVENTS:
            self.events[int(msg.tick)] = int(msg.delivered_total)
            self.deliveries += [(int(e.tick), int(e.robot_id)) for e in msg.events if e.type == 2]
        elif topic == topics.MARKERS:
            self._markers(msg)
        elif topic == topics.STATUS:
            self.status = json.loads(msg.data)
        elif topic.endswith("/" + topics.OBSERVATION):
            pose = msg.pose
            self.obs[(int(msg.tick), int(msg.robot_id))] = (
                pose.x,
                pose.y,
                pose.theta,
                msg.carrying,
            )
            self.times[int(msg.tick)] = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        elif topic.endswith("/" + topics.DECISION):
            self.decisions.setdefault(int(msg.robot_id), []).append(msg)
        elif topic.endswith("/" + topics.COMMAND):
            self.commands.setdefault(int(msg.robot_id), []).append(int(msg.tick))

    def run(self, path: Path, counts, types, wall: float, robots: int) -> Run:
        keys = self.obs.keys()
        robots = robots or (1 + max((r for _, r in keys), default=-1))
        last = max((t for t, _ in keys), default=-1)
        ticks = np.arange(last + 1)
        pose = np.full((len(ticks), robots, 3), np.nan)
        carrying = np.zeros((len(ticks), robots), dtype=bool)
        for (tick, robot), (x, y, theta, carry) in self.obs.items():
            if robot < robots:
                pose[tick, robot] = (x, y, theta)
                carrying[tick, robot] = carry
        delivered = np.full(len(ticks), np.nan)
        for tick, total in self.events.items():
            if tick <= last:
                delivered[tick] = total
        dt = self.times[1] - self.times[0] if 0 in self.times and 1 in self.times else 0.1
        return Run(
            path=path,
            counts=counts,
            types=types,
            wall_duration=wall,
            robots=robots,
            ticks=ticks,
            dt=round(dt, 9),
            pose=pose,
            carrying=carrying,
            delivered_total=delivered,
            deliveries=sorted(self.deliveries),
            decisions={r: _decisions(m) for r, m in sorted(self.decisions.items())},
            status=self.status,
            command_ticks={r: np.array(t) for r, t in sorted(self.commands.items())},
            side=self.side,
            bases=self.bases,
            pucks=sorted(self.pucks, key=lambda item: item[0]),
        )


def _decisions(msgs: list[Any]) -> Decisions:
    msgs = sorted(msgs, key=lambda m: (m.tick, m.stage))
    width = max((len(m.votes) for m in msgs), default=0)
    votes = np.array([np.asarray(m.votes) for m in msgs]) if width else np.zeros((len(msgs), 0))
    return Decisions(
        tick=np.array([m.tick for m in msgs], dtype=np.int64),
        stage=np.array([m.stage for m in msgs], dtype=np.int64),
        action=np.array([m.action for m in msgs], dtype=np.int64),
        votes=votes.astype(np.int64),
        sensor_state=np.array([np.asarray(m.sensor_state) for m in msgs], dtype=np.int64).reshape(
            len(msgs), 8
        ),
        previous_valid=np.array([m.previous_valid for m in msgs], dtype=bool),
        previous_reward=np.array([m.previous_reward for m in msgs], dtype=float),
        previous_collision_time=np.array([m.previous_collision_time for m in msgs], dtype=float),
        previous_productive_time=np.array([m.previous_productive_time for m in msgs], dtype=float),
    )


def read_run(path: str | Path, robots: int = 0, progress: bool = False) -> Run:
    """Read the bag of `path` (a bag or run directory) into a `Run`.

    `robots` fixes N (0: from the robot ids seen); `progress` shows a bar.
    """
    bag = bag_path(path)
    collect = _Collect()
    try:
        with AnyReader([bag]) as reader:
            counts = Counter({c.topic: c.msgcount for c in reader.connections})
            types = {c.topic: c.msgtype for c in reader.connections}
            messages = reader.messages()
            if progress:
                from tqdm import tqdm

                messages = tqdm(messages, total=sum(counts.values()), unit="msg", desc="reading")
            first = last = None
            for connection, stamp, raw in messages:
                first = stamp if first is None else min(first, stamp)
                last = stamp if last is None else max(last, stamp)
                if connection.topic == topics.CLOCK:
                    continue
                collect.add(connection.topic, reader.deserialize(raw, connection.msgtype))
    except Exception as error:
        if isinstance(error, BagError):
            raise
        raise BagError(f"{bag}: cannot read the bag: {error}") from error
    wall = 0.0 if first is None else (last - first) * 1e-9
    custom = custom_data(bag)
    if custom.get("swarm_rl.log_time") == "sim":  # log times are simulated: wall time kept apart
        wall = float(custom.get("swarm_rl.wall_seconds", 0.0))
    return collect.run(bag, dict(sorted(counts.items())), types, wall, robots)


def custom_data(bag: Path) -> dict[str, str]:
    """``custom_data`` of the bag's ``metadata.yaml`` ({} without one)."""
    import yaml

    try:
        meta = yaml.safe_load((bag / "metadata.yaml").read_text())
    except (OSError, yaml.YAMLError):
        return {}
    return dict(meta.get("rosbag2_bagfile_information", {}).get("custom_data") or {})
