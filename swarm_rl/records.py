"""What the robot core reports: decision records per stage and per-robot stage counters."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DecisionRecord:
    """One robot's decision at the start of one stage (the ROS DecisionRecord's fields)."""

    tick: int
    time: float
    """Simulated time the stage began, s."""
    row: int
    """Row in the batch."""
    robot_id: int
    stage: int
    """k, this robot's stage counter from 0."""
    method: str
    action_space: str
    """'vectorial' or 'algorithmic'."""
    sensor_state: tuple[int, ...]
    """8 per-sensor states (binary, or extended for the extended modular method)."""
    full_state: int
    """0..255, bit i = sensor i blocked."""
    votes: tuple[int, ...]
    """8 per-sensor votes (modular), else empty."""
    distribution: tuple[float, ...]
    action: int
    robots_in_collision: int
    learning: bool
    previous_valid: bool
    previous_collision_time: float
    """C_{k-1}, s (NaN when not valid)."""
    previous_productive_time: float
    """P_{k-1}, s (NaN when not valid)."""
    previous_reward: float
    """The configured reward of stage k-1 (ei: a cost; NaN when not valid)."""


@dataclass(frozen=True)
class Decisions:
    """The decisions of the M robots whose stage began in one tick (arrays (M, ...))."""

    tick: int
    time: float
    method: str
    action_space: str
    learning: bool
    rows: np.ndarray
    """Batch rows (M,)."""
    robot_ids: np.ndarray
    """Robot ids (M,)."""
    stage: np.ndarray
    """k per robot (M,)."""
    sensor_state: np.ndarray
    """(M, 8)."""
    full_state: np.ndarray
    """(M,)."""
    votes: np.ndarray | None
    """(M, 8) for modular, else None."""
    distribution: np.ndarray
    """(M, A)."""
    action: np.ndarray
    """(M,)."""
    robots_in_collision: np.ndarray
    """n (M,)."""
    previous_valid: np.ndarray
    """(M,) bool: False for stage 0."""
    previous_collision_time: np.ndarray
    """C_{k-1} (M,) s, NaN when not valid."""
    previous_productive_time: np.ndarray
    """P_{k-1} (M,) s, NaN when not valid."""
    previous_reward: np.ndarray
    """Reward of stage k-1 (M,), NaN when not valid."""

    def __len__(self) -> int:
        return len(self.rows)

    def records(self) -> Iterator[DecisionRecord]:
        """One `DecisionRecord` per robot, plain Python values (for ROS messages, logs)."""
        for j in range(len(self.rows)):
            yield DecisionRecord(
                tick=self.tick,
                time=self.time,
                row=int(self.rows[j]),
                robot_id=int(self.robot_ids[j]),
                stage=int(self.stage[j]),
                method=self.method,
                action_space=self.action_space,
                sensor_state=tuple(int(v) for v in self.sensor_state[j]),
                full_state=int(self.full_state[j]),
                votes=() if self.votes is None else tuple(int(v) for v in self.votes[j]),
                distribution=tuple(float(v) for v in self.distribution[j]),
                action=int(self.action[j]),
                robots_in_collision=int(self.robots_in_collision[j]),
                learning=self.learning,
                previous_valid=bool(self.previous_valid[j]),
                previous_collision_time=float(self.previous_collision_time[j]),
                previous_productive_time=float(self.previous_productive_time[j]),
                previous_reward=float(self.previous_reward[j]),
            )


@dataclass(frozen=True)
class StageCounters:
    """Per-robot stage statistics since the last `reset_counters` (arrays (B,))."""

    stages: np.ndarray
    """Stages begun."""
    completed: np.ndarray
    """Stages completed (their next stage began), the ones C and P are known for."""
    collision_time: np.ndarray
    """Sum of C over completed stages, s."""
    productive_time: np.ndarray
    """Sum of P over completed stages, s."""
    reward: np.ndarray
    """Sum of the configured reward over completed stages."""

    @property
    def mean_collision_time(self) -> np.ndarray:
        """Mean C per completed stage (B,) s, NaN without one."""
        return _mean(self.collision_time, self.completed)

    @property
    def mean_productive_time(self) -> np.ndarray:
        """Mean P per completed stage (B,) s, NaN without one."""
        return _mean(self.productive_time, self.completed)

    @property
    def mean_reward(self) -> np.ndarray:
        """Mean reward per completed stage (B,), NaN without one."""
        return _mean(self.reward, self.completed)


def _mean(total: np.ndarray, count: np.ndarray) -> np.ndarray:
    out = np.full(total.shape, np.nan)
    np.divide(total, count, out=out, where=count > 0)
    return out
