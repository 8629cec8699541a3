"""Tick-level environments: an outside learner drives every robot's motors.

- `ForagingParallelEnv`: a `pettingzoo.ParallelEnv` over one `sim_world.World`;
  the agents are ``robot_0 .. robot_{N-1}``, every agent acts every tick.
- `ForagingVectorEnv`: a `gymnasium.vector.VectorEnv` over a `WorldBatch` of
  ``num_envs`` worlds; one sub-environment is one swarm, its observation
  ``(N, OBS_SIZE)``, its action ``(N, 2)`` and its reward the swarm's
deliveries in the tick (each robot's in ``info["robot_rewards"]``,
``(num_envs, N)``). All worlds share the fixed
  horizon, so they end (truncate) together and reset together on the next
  step (Gymnasium's next-step autoreset).

Observation of one robot (float32, ``OBS_SIZE`` = 27), each part in [0, 1]
or [-1, 1]:

    [0:8)    ranges / range_max per sensor (sector i at i * 45 deg
             counter-clockwise from the heading); 1 where nothing is in range
             (the world's ``inf``)
    [8:16)   1 where the nearest object in that sector is a robot
    [16:24)  1 where it is a wall
    [24]     1 while the robot carries a puck
    [25:27)  cos and sin of the bearing of the nearest base, relative to the
             heading (what the paper's foraging behaviour steers by)

Action of one robot (float32, 2): forward speed in m/s in
``[-max_linear, max_linear]`` and turn rate in rad/s in
``[-max_angular, max_angular]`` (the world's limits, 0.25 m/s and 375 deg/s
for a Krembot). The robot's LEDs show searching or carrying by themselves.

Reward of one robot: 1 for each puck it delivers in the tick, else 0.
No episode terminates; every one is truncated after ``max_cycles`` ticks.
Reset options ``poses`` and ``pucks`` are passed to the world (scripted
starts, `WorldBatch.reset`); other keys are ignored, as the Farama APIs
expect. Seeds: ``reset(seed=s)`` runs exactly ``World.reset(seed=s)``; with no seed,
the next reset uses the previous seed + 1 (starting from 0), so a sequence of
episodes is reproducible as well.
"""

from __future__ import annotations

from typing import Any, ClassVar

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector.utils import batch_space
from pettingzoo import ParallelEnv

from sim_world import WorldConfig, load_world_config
from swarm_contracts import fmath
from swarm_contracts.types import (
    KIND_ROBOT,
    KIND_WALL,
    LED_CARRYING,
    LED_SEARCHING,
    Command,
    Observation,
)

__all__ = ["OBS_SIZE", "ForagingParallelEnv", "ForagingVectorEnv", "encode_observation"]

OBS_SIZE = 27


def _config(arena: str, world_config: WorldConfig | None) -> WorldConfig:
    return world_config if world_config is not None else load_world_config(arena=arena)


def _check(robots: int, max_cycles: int) -> None:
    if not isinstance(robots, int) or robots < 1:
        raise ValueError(f"robots must be a positive integer, got {robots!r}")
    if not isinstance(max_cycles, int) or max_cycles < 1:
        raise ValueError(f"max_cycles must be a positive integer, got {max_cycles!r}")


def _spaces(config: WorldConfig) -> tuple[spaces.Box, spaces.Box]:
    low = np.zeros(OBS_SIZE, dtype=np.float32)
    low[25:27] = -1.0
    observation = spaces.Box(low, np.ones(OBS_SIZE, dtype=np.float32), dtype=np.float32)
    limit = np.array([config.robot.max_linear, config.robot.max_angular], dtype=np.float32)
    return observation, spaces.Box(-limit, limit, dtype=np.float32)


def encode_observation(obs: Observation, config: WorldConfig) -> np.ndarray:
    """(B, OBS_SIZE) float32 observations of a world observation (module docstring)."""
    out = np.empty((len(obs.carrying), OBS_SIZE), dtype=np.float32)
    range_max = config.sensor.range_max
    out[:, 0:8] = np.minimum(np.where(np.isfinite(obs.ranges), obs.ranges, range_max), range_max)
    out[:, 0:8] /= range_max
    out[:, 8:16] = obs.kinds == KIND_ROBOT
    out[:, 16:24] = obs.kinds == KIND_WALL
    out[:, 24] = obs.carrying
    centres = config.arena.base_centres()
    diff = centres[None, :, :] - obs.pose[:, None, :2]
    nearest = (diff[:, :, 0] * diff[:, :, 0] + diff[:, :, 1] * diff[:, :, 1]).argmin(axis=1)
    d = diff[np.arange(len(diff)), nearest]
    sin, cos = fmath.sincos(fmath.atan2(d[:, 1], d[:, 0]) - obs.pose[:, 2])
    out[:, 25], out[:, 26] = cos, sin
    return out


def _world_options(options: dict[str, Any] | None) -> dict[str, Any]:
    """The reset options the world takes (``poses``, ``pucks``); others are ignored."""
    return {k: v for k, v in (options or {}).items() if k in ("poses", "pucks")}


def _command(actions: np.ndarray, carrying: np.ndarray, limits: spaces.Box) -> Command:
    actions = np.asarray(actions, dtype=np.float64)
    if not np.isfinite(actions).all():
        raise ValueError("actions must be finite (speed m/s, turn rate rad/s)")
    clipped = np.clip(actions, limits.low, limits.high)
    led = np.where(carrying, LED_CARRYING, LED_SEARCHING).astype(np.uint8)
    return Command(linear=clipped[:, 0], angular=clipped[:, 1], led=led)


class ForagingParallelEnv(ParallelEnv):
    """N robots foraging in one world; every robot acts every tick (module docstring)."""

    metadata: ClassVar[dict[str, Any]] = {"name": "swarm_foraging_tick_v0", "render_modes": []}

    def __init__(
        self,
        robots: int = 4,
        arena: str = "arena1",
        max_cycles: int = 3000,
        world_config: WorldConfig | None = None,
    ) -> None:
        from sim_world.backend import make_world  # the compiled kernels load here

        _check(robots, max_cycles)
        self.config = _config(arena, world_config)
        self.max_cycles = max_cycles
        self.world = make_world(self.config, robots)
        self.possible_agents = [f"robot_{i}" for i in range(robots)]
        self.agents: list[str] = []
        self._observation_space, self._action_space = _spaces(self.config)
        self._seed: int | None = None
        self._carrying = np.zeros(robots, dtype=bool)

    def observation_space(self, agent: str) -> spaces.Box:
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Box:
        return self._action_space

    def _next_seed(self, seed: int | None) -> int:
        if seed is None:
            seed = 0 if self._seed is None else self._seed + 1
        self._seed = int(seed)
        return self._seed

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        obs, _ = self.world.reset(seed=self._next_seed(seed), options=_world_options(options))
        self.agents = list(self.possible_agents)
        self._carrying = obs.carrying.copy()
        encoded = encode_observation(obs, self.config)
        return {a: encoded[i] for i, a in enumerate(self.agents)}, {a: {} for a in self.agents}

    def step(self, actions: dict[str, np.ndarray]) -> tuple[dict, dict, dict, dict, dict]:
        if not self.agents:
            raise RuntimeError("step after the episode ended: call reset()")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for {missing[:3]}{'...' if len(missing) > 3 else ''}")
        stacked = np.stack(
            [np.asarray(actions[a], dtype=np.float64) for a in self.possible_agents]
        )
        obs, events = self.world.step(_command(stacked, self._carrying, self._action_space))
        self._carrying = obs.carrying.copy()
        encoded = encode_observation(obs, self.config)
        done = self.world.tick >= self.max_cycles
        agents = self.agents
        observations = {a: encoded[i] for i, a in enumerate(agents)}
        rewards = {a: float(events.delivered[i]) for i, a in enumerate(agents)}
        terminations = {a: False for a in agents}
        truncations = {a: done for a in agents}
        infos = {a: {} for a in agents}
        if done:
            self.agents = []
        return observations, rewards, terminations, truncations, infos


class ForagingVectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` swarms of N robots in one `WorldBatch` (module docstring)."""

    metadata: ClassVar[dict[str, Any]] = {
        "autoreset_mode": gymnasium.vector.AutoresetMode.NEXT_STEP
    }

    def __init__(
        self,
        num_envs: int = 8,
        robots: int = 4,
        arena: str = "arena1",
        max_cycles: int = 3000,
        world_config: WorldConfig | None = None,
    ) -> None:
        from sim_world.backend import make_world_batch

        _check(robots, max_cycles)
        if not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        self.config = _config(arena, world_config)
        self.num_envs, self.robots, self.max_cycles = num_envs, robots, max_cycles
        self.batch = make_world_batch(self.config, robots, num_envs)
        one_obs, one_act = _spaces(self.config)
        self._robot_action = one_act
        self.single_observation_space = spaces.Box(
            np.broadcast_to(one_obs.low, (robots, OBS_SIZE)),
            np.broadcast_to(one_obs.high, (robots, OBS_SIZE)),
            dtype=np.float32,
        )
        self.single_action_space = spaces.Box(
            np.broadcast_to(one_act.low, (robots, 2)),
            np.broadcast_to(one_act.high, (robots, 2)),
            dtype=np.float32,
        )
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._seeds: list[int] | None = None
        self._carrying = np.zeros(num_envs * robots, dtype=bool)
        self._needs_reset = False

    def _observe(self, obs: Observation) -> np.ndarray:
        self._carrying = obs.carrying.copy()
        return encode_observation(obs, self.config).reshape(self.num_envs, self.robots, OBS_SIZE)

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        if seed is None:
            first = 0 if self._seeds is None else self._seeds[-1] + 1
            seeds = list(range(first, first + self.num_envs))
        elif isinstance(seed, int):
            seeds = list(range(seed, seed + self.num_envs))
        else:
            seeds = [int(s) for s in seed]
        self._seeds = seeds
        obs, _ = self.batch.reset(seeds=seeds, options=_world_options(options))
        self._needs_reset = False
        return self._observe(obs), {"seeds": np.array(seeds)}

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        if self._seeds is None:
            raise RuntimeError("call reset() before step()")
        zeros = np.zeros(self.num_envs, dtype=bool)
        if self._needs_reset:  # next-step autoreset: this step's actions are ignored
            obs, info = self.reset()
            info["robot_rewards"] = np.zeros((self.num_envs, self.robots))
            return obs, np.zeros(self.num_envs), zeros, zeros.copy(), info
        actions = np.asarray(actions, dtype=np.float64)
        if actions.shape != self.action_space.shape:
            raise ValueError(
                f"actions must be shaped {self.action_space.shape}, got {actions.shape}"
            )
        flat = actions.reshape(self.num_envs * self.robots, 2)
        obs, events = self.batch.step(_command(flat, self._carrying, self._robot_action))
        robot_rewards = events.delivered.astype(np.float64).reshape(self.num_envs, self.robots)
        done = self.batch.tick >= self.max_cycles
        self._needs_reset = done
        truncated = np.full(self.num_envs, done)
        info = {"robot_rewards": robot_rewards}
        return self._observe(obs), robot_rewards.sum(axis=1), zeros, truncated, info
