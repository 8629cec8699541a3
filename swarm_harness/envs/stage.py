"""The paper's decision problem as a stage-level PettingZoo environment.

The robots forage as the paper's robots do (`swarm_rl.robot.RobotBatch`:
search, pick up, home, the collision stages and their rewards); only the
choice of the avoidance action when a collision stage begins is left to the
outside learner, in place of the modular method or any other. A step of
`ForagingStageEnv` advances the world tick by tick until at least one robot
begins a stage (or the horizon is reached), so consecutive steps are
separated by a variable simulated time: a semi-MDP step.

Each step every live agent gets an observation (PettingZoo's parallel API
wants one per live agent), ``MultiBinary(9)``:

    [0:8)  the robot's state: 1 where a robot is within the collision radius
           of that sensor (the binary per-sensor state of the paper; the
           8 bits together are the full state of R-learning and CT-Q)
    [8]    1 if this robot must act now (its stage begins), else 0

Only the robots whose bit 8 is 1 act: their action (``Discrete(8)``,
vectorial: heading ``j * 45`` degrees counter-clockwise from the current
heading, run for the configured action time) is used; the actions of the
others are ignored (they may be any valid action or missing). The reward of
a robot is the configured stage reward's utility (``reward``: ``delta``,
``omega`` or ``ei``; docs/model.md) of the stage that finishes as its next
stage begins, given in the same step as that robot's next decision;
``infos[agent]`` has ``"duration"`` (the finished stage's tau = C + P, s,
for discounting; 0 when none finished), ``"decide"`` (bit 8) and the
simulated ``"time"``. No episode terminates; all are truncated at
``max_cycles`` ticks (stages still open then give no reward).

The environment runs the robot core in a worker thread that waits while a
decision is pending, so that the robot core's tick order is kept exactly;
the two never run at once, and a seed gives one run every time.
"""

from __future__ import annotations

import queue
import threading
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from sim_world import WorldConfig, load_world_config
from swarm_harness.envs.tick import _check
from swarm_rl import actions as action_spaces
from swarm_rl.config import RobotConfig, load_robot_config
from swarm_rl.encodings import REWARD
from swarm_rl.methods import Choice, Method, StageInput, Transition

__all__ = ["ForagingStageEnv"]

_STOP = object()


class _StoppedError(Exception):
    """The environment was reset or closed while the worker waited."""


class _ExternalMethod(Method):
    """A method whose decisions come from the environment's caller."""

    name = "external"

    def __init__(self, config: RobotConfig, robots: int, env: ForagingStageEnv) -> None:
        super().__init__(config, robots)
        self._env = env

    def decide(self, stage: StageInput, learning: bool) -> Choice:
        chosen = self._env._ask(stage.rows, stage.block)
        distribution = np.zeros((len(chosen), action_spaces.VECTORIAL_ACTIONS))
        distribution[np.arange(len(chosen)), chosen] = 1.0
        return Choice(
            action=chosen,
            heading=action_spaces.vectorial_heading(chosen),
            distribution=distribution,
            greedy=np.ones(len(chosen), dtype=bool),
        )

    def learn(self, done: Transition) -> None:
        self._env._finished(done.rows, done.utility, done.duration)


class ForagingStageEnv(ParallelEnv):
    """N foraging robots; the outside learner picks each collision stage's action."""

    metadata: ClassVar[dict[str, Any]] = {"name": "swarm_foraging_stage_v0", "render_modes": []}

    def __init__(
        self,
        robots: int = 8,
        arena: str = "arena1",
        reward: str = "delta",
        max_cycles: int = 6000,
        world_config: WorldConfig | None = None,
        robot_config: RobotConfig | None = None,
    ) -> None:
        from swarm_contracts.configio import with_overrides

        _check(robots, max_cycles)
        REWARD.code(reward)  # a ValueError naming the rewards when it is none of them
        self.world_config = world_config or load_world_config(arena=arena)
        base = robot_config or load_robot_config()
        # a vectorial method without a learner fills the settings; its decisions are replaced
        self.robot_config = with_overrides(base, {"method.name": "random", "reward.kind": reward})
        self.robots, self.max_cycles = robots, max_cycles
        self.possible_agents = [f"robot_{i}" for i in range(robots)]
        self.agents: list[str] = []
        self._observation_space = spaces.MultiBinary(9)
        self._action_space = spaces.Discrete(action_spaces.VECTORIAL_ACTIONS)
        self._seed: int | None = None
        self._worker: threading.Thread | None = None
        self._to_env: queue.Queue = queue.Queue()
        self._to_worker: queue.Queue = queue.Queue()
        self.world: Any = None
        self.robot_batch: Any = None

    def observation_space(self, agent: str) -> spaces.MultiBinary:
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._action_space

    # the worker's side -------------------------------------------------------

    def _ask(self, rows: np.ndarray, block: np.ndarray) -> np.ndarray:
        self._to_env.put(("decide", rows.copy(), block.copy()))
        answer = self._to_worker.get()
        if answer is _STOP:
            raise _StoppedError
        return answer

    def _finished(self, rows: np.ndarray, utility: np.ndarray, duration: np.ndarray) -> None:
        self._rewards[rows] += utility
        self._durations[rows] = duration

    def _run(self, obs: Any) -> None:
        try:
            if self._to_worker.get() is _STOP:
                return
            while self.world.tick < self.max_cycles:
                command = self.robot_batch.act(obs)
                obs, events = self.world.step(command)
                self.delivered += events.delivered
            self._to_env.put(("end", None, None))
        except _StoppedError:
            return
        except BaseException as error:  # reported by the caller's step
            self._to_env.put(("error", error, None))

    # the caller's side -------------------------------------------------------

    def _stop_worker(self) -> None:
        if self._worker is not None and self._worker.is_alive():
            self._to_worker.put(_STOP)
            self._worker.join(timeout=30)
        self._worker = None
        self._to_env, self._to_worker = queue.Queue(), queue.Queue()

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        from sim_world.backend import make_world
        from swarm_rl.robot import ArenaGeometry, RobotBatch

        self._stop_worker()
        self._seed = (
            int(seed) if seed is not None else (0 if self._seed is None else self._seed + 1)
        )
        self.world = make_world(self.world_config, self.robots)
        obs, _ = self.world.reset(seed=self._seed)
        geometry = ArenaGeometry.from_arena(self.world_config.arena)
        self.robot_batch = RobotBatch.for_worlds(
            self.robot_config,
            geometry,
            [self._seed],
            self.robots,
            dt=self.world_config.dt,
            learning=True,
        )
        self.robot_batch.method = _ExternalMethod(self.robot_config, self.robots, self)
        self.delivered = np.zeros(self.robots, dtype=np.int64)
        self._rewards = np.zeros(self.robots)
        self._durations = np.zeros(self.robots)
        self._state = np.zeros((self.robots, 9), dtype=np.int8)
        self._pending = np.zeros(0, dtype=np.int64)
        self.agents = list(self.possible_agents)
        self._worker = threading.Thread(target=self._run, args=(obs,), daemon=True)
        self._worker.start()
        self._to_worker.put(None)  # go
        observations, _, _, _, infos = self._advance()
        return observations, infos

    def _advance(self) -> tuple[dict, dict, dict, dict, dict]:
        kind, rows, block = self._to_env.get()
        if kind == "error":
            self.agents = []
            raise RuntimeError(f"the robot core failed: {rows!r}") from rows
        done = kind == "end"
        self._state[:, 8] = 0
        if not done:
            self._state[rows, :8] = block
            self._state[rows, 8] = 1
            self._pending = rows
        agents = self.agents
        rewards = {a: float(self._rewards[i]) for i, a in enumerate(agents)}
        time = self.world.tick * self.world_config.dt
        infos = {
            a: {
                "decide": bool(self._state[i, 8]),
                "duration": float(self._durations[i]),
                "time": time,
            }
            for i, a in enumerate(agents)
        }
        observations = {a: self._state[i].copy() for i, a in enumerate(agents)}
        self._rewards[:] = 0.0
        self._durations[:] = 0.0
        terminations = {a: False for a in agents}
        truncations = {a: done for a in agents}
        if done:
            self.agents = []
            self._worker = None
        return observations, rewards, terminations, truncations, infos

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        if not self.agents:
            raise RuntimeError("step after the episode ended: call reset()")
        chosen = np.empty(len(self._pending), dtype=np.int64)
        for k, row in enumerate(self._pending):
            agent = self.possible_agents[row]
            if agent not in actions:
                raise ValueError(
                    f"{agent} must act (its collision stage begins) but got no action"
                )
            action = actions[agent]
            if not self._action_space.contains(np.int64(action)):
                raise ValueError(f"{agent}: action must be an integer 0..7, got {action!r}")
            chosen[k] = int(action)
        self._to_worker.put(chosen)
        return self._advance()

    def close(self) -> None:
        self._stop_worker()
