"""Collision-stage bookkeeping (paper Section 3), batched over robots.

Stage k of a robot begins when its avoidance method is called and a_k is
chosen. C_k runs from then to the first tick at which the robot is clear,
P_k from then until stage k+1 begins; at that moment the reward of
(s_k, a_k) is computed and handed to the learner. Durations are whole ticks
times dt, so a robot in its own process measures exactly the same values.

The per-robot arrays live in `StageBook.arrays` (saved with the runtime
state); `previous` packs what stage k's learner update needs, one int row
per robot: sensor states (8), votes (8), full state, action, greedy, n.
"""

from __future__ import annotations

import numpy as np

from swarm_contracts import fmath
from swarm_contracts.types import SENSORS

from . import rewards
from .config import RewardConfig
from .methods.base import Choice, Method, Transition
from .records import StageCounters

_STATE = slice(0, SENSORS)
_VOTES = slice(SENSORS, 2 * SENSORS)
_FULL, _ACTION, _GREEDY, _N = 2 * SENSORS, 2 * SENSORS + 1, 2 * SENSORS + 2, 2 * SENSORS + 3
_PREVIOUS = 2 * SENSORS + 4
# columns of `totals`
_DONE, _C, _P, _R = 0, 1, 2, 3


class StageBook:
    """Stage counters, timings and the previous stage's (s, a, n) for B robots."""

    def __init__(self, robots: int, dt: float, reward: RewardConfig) -> None:
        self.dt = dt
        self.reward_config = reward
        self.arrays: dict[str, np.ndarray] = {
            "stage": np.zeros(robots, dtype=np.int64),
            "stage_start": np.zeros(robots, dtype=np.int64),
            # tick the running stage's C ended; -1 while still in collision
            "clear_tick": np.zeros(robots, dtype=np.int64),
            "previous": np.zeros((robots, _PREVIOUS), dtype=np.int64),
            "totals": np.zeros((robots, 4)),
            "counted_stages": np.zeros(robots, dtype=np.int64),
        }
        self.tracks_progress = reward.kind == "progress"
        """Whether the book keeps each stage's start and course (the progress reward)."""
        if self.tracks_progress:
            self.arrays["start_xy"] = np.zeros((robots, 2))
            self.arrays["start_course"] = np.zeros(robots)
        a = self.arrays
        self.stage, self.clear_tick, self.previous = a["stage"], a["clear_tick"], a["previous"]
        self.stage_start, self.totals = a["stage_start"], a["totals"]

    def note_clear(self, tick: int, any_block: np.ndarray) -> None:
        """C ends at the first tick a robot in collision is clear; any_block (B,) bool."""
        self.clear_tick[(self.clear_tick < 0) & ~any_block] = tick

    def progress(self, rows: np.ndarray, xy: np.ndarray) -> np.ndarray:
        """The running stages' progress (M,) m: the displacement from the stage's start to
        `xy` (M, 2) along the course held when it began (`mark_course`)."""
        course = self.arrays["start_course"][rows]
        moved = xy - self.arrays["start_xy"][rows]
        sin, cos = fmath.sincos(course)
        return moved[:, 0] * cos + moved[:, 1] * sin

    def mark_course(self, rows: np.ndarray, xy: np.ndarray, course: np.ndarray) -> None:
        """The beginning stages' start (M, 2) m and foraging course (M,) rad, world frame."""
        self.arrays["start_xy"][rows] = xy
        self.arrays["start_course"][rows] = course

    def close(
        self,
        rows: np.ndarray,
        tick: int,
        next_full: np.ndarray,
        method: Method,
        learning: bool,
        progress: np.ndarray | None = None,
    ) -> dict[str, np.ndarray]:
        """Finish the running stage of `rows` (M,) now: C, P, reward, counters, learning.

        `progress` (M,) m: the stages' progress, for the progress reward only.
        Returns the record fields ``previous_*`` (M,) (NaN for robots at stage 0).
        """
        valid = self.stage[rows] > 0
        start = self.stage_start[rows]
        clear = self.clear_tick[rows]
        length = tick - start  # the stage's duration in ticks
        c_ticks = np.where(clear >= 0, clear - start, length)
        c = c_ticks * self.dt
        p = (length - c_ticks) * self.dt
        prev = self.previous[rows]
        value = rewards.reward(self.reward_config, c, p, prev[:, _N], progress)
        cv, pv, vv = c, p, value  # the completed stages' values
        cvt = c_ticks
        if not np.logical_and.reduce(valid):
            rows, prev, length, next_full, cvt = (
                rows[valid],
                prev[valid],
                length[valid],
                next_full[valid],
                c_ticks[valid],
            )
            cv, pv, vv = c[valid], p[valid], value[valid]
            c, p, value = (np.where(valid, x, np.nan) for x in (c, p, value))
        if len(rows):
            done = np.empty((len(rows), 4))  # columns _DONE, _C, _P, _R
            done[:, _DONE] = 1.0
            done[:, _C] = cv
            done[:, _P] = pv
            done[:, _R] = vv
            self.totals[rows] += done
        if learning and len(rows):
            method.learn(
                Transition(
                    rows=rows,
                    sensor_state=prev[:, _STATE],
                    full_state=prev[:, _FULL],
                    action=prev[:, _ACTION],
                    votes=prev[:, _VOTES],
                    greedy=prev[:, _GREEDY].astype(bool),
                    reward=vv,
                    utility=rewards.utility(self.reward_config, vv),
                    duration=length * self.dt,
                    next_full_state=next_full,
                    c_ticks=cvt,
                    p_ticks=length - cvt,
                    n=prev[:, _N],
                )
            )
        return {
            "previous_valid": valid,
            "previous_collision_time": c,
            "previous_productive_time": p,
            "previous_reward": value,
        }

    def begin(
        self,
        rows: np.ndarray,
        tick: int,
        sensor_state: np.ndarray,
        full: np.ndarray,
        choice: Choice,
        n: np.ndarray,
    ) -> None:
        """Stage k+1 of `rows` (M,) begins now with `choice`; remember (s, a, n)."""
        votes = np.zeros_like(sensor_state) if choice.votes is None else choice.votes
        columns = (full, choice.action, choice.greedy, n)
        self.previous[rows] = np.concatenate(
            (sensor_state, votes, *(c[:, None] for c in columns)), axis=1
        )
        self.stage[rows] += 1
        self.stage_start[rows] = tick
        self.clear_tick[rows] = -1

    def counters(self) -> StageCounters:
        """Per-robot statistics since the last `reset_counters` (copies)."""
        t = self.totals
        return StageCounters(
            stages=self.stage - self.arrays["counted_stages"],
            completed=t[:, _DONE].astype(np.int64),
            collision_time=t[:, _C].copy(),
            productive_time=t[:, _P].copy(),
            reward=t[:, _R].copy(),
        )

    def reset_counters(self) -> None:
        """Start the counters afresh."""
        self.arrays["counted_stages"][:] = self.stage
        self.totals[:] = 0.0
