"""Train a tiny learner of your own on the stage-level environment.

    python -m swarm_harness.envs.example [--robots 8] [--train-episodes 3] [--seeds 3]

The learner is a table shared by the robots: for each full state (which of
the 8 sensors see a robot within the collision radius, 256 states) and each
of the 8 headings, the mean reward of the stages that began with that
choice (a contextual bandit; the stage reward already sums the stage's C and
P). It explores epsilon-greedily while it trains, then acts greedily. The
script compares it with uniformly random choices on the same evaluation
seeds (and the same seeds for the robots' own draws): the mean stage reward
(what it learns) and the pucks delivered (what the paper measures), with
the machine it ran on. About 30 s on one core.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from swarm_harness.envs.stage import ForagingStageEnv

_BITS = 1 << np.arange(8)


def full_state(observation: np.ndarray) -> int:
    """0..255 from an observation's 8 state bits."""
    return int(observation[:8].astype(np.int64) @ _BITS)  # exact: integers


class TableLearner:
    """Mean stage reward per (full state, heading), shared by every robot."""

    def __init__(self, epsilon: float, seed: int) -> None:
        self.mean = np.zeros((256, 8))
        self.count = np.zeros((256, 8), dtype=np.int64)
        self.epsilon = epsilon
        self.rng = np.random.default_rng(seed)

    def act(self, state: int, explore: bool) -> int:
        if explore and self.rng.random() < self.epsilon:
            return int(self.rng.integers(8))
        tried = self.count[state] > 0
        if not tried.any():
            return int(self.rng.integers(8))
        values = np.where(tried, self.mean[state], -np.inf)
        best = np.flatnonzero(values == values.max())
        return int(self.rng.choice(best))

    def update(self, state: int, action: int, reward: float) -> None:
        self.count[state, action] += 1
        self.mean[state, action] += (reward - self.mean[state, action]) / self.count[state, action]


def run_episode(
    env: ForagingStageEnv,
    seed: int,
    learner: TableLearner | None,
    explore: bool,
    rng: np.random.Generator,
) -> tuple[float, int]:
    """(mean stage reward, pucks delivered) of one episode; `learner` None: random choices."""
    observations, infos = env.reset(seed=seed)
    running: dict[str, tuple[int, int]] = {}  # the (state, action) each robot's stage began with
    total, stages = 0.0, 0
    while env.agents:
        actions = {}
        for agent in env.agents:
            if infos[agent]["decide"]:
                state = full_state(observations[agent])
                action = int(rng.integers(8)) if learner is None else learner.act(state, explore)
                actions[agent] = action
                running[agent] = (state, action)
        observations, rewards, _, _, infos = env.step(actions)
        for agent, reward in rewards.items():
            if infos[agent]["duration"] > 0:  # the stage `running[agent]` began has finished
                total, stages = total + reward, stages + 1
                if learner is not None and explore:
                    learner.update(*running[agent], reward)
    return total / max(stages, 1), int(env.delivered.sum())


def _cpu() -> str:
    try:
        with open("/proc/cpuinfo") as info:
            for line in info:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robots", type=int, default=8)
    parser.add_argument("--arena", default="arena1")
    parser.add_argument(
        "--minutes", type=float, default=10.0, help="simulated minutes per episode"
    )
    parser.add_argument("--train-episodes", type=int, default=3)
    parser.add_argument("--seeds", type=int, default=3, help="evaluation episodes (seeds 1000..)")
    parser.add_argument("--epsilon", type=float, default=0.2)
    opts = parser.parse_args(argv)
    if opts.robots < 1 or opts.minutes <= 0 or opts.train_episodes < 1 or opts.seeds < 1:
        parser.error("--robots, --minutes, --train-episodes and --seeds must be positive")
    if not 0.0 <= opts.epsilon <= 1.0:
        parser.error("--epsilon must be within 0..1")
    print(f"machine: {_cpu()}, Python {platform.python_version()}")
    env = ForagingStageEnv(robots=opts.robots, arena=opts.arena)
    env.max_cycles = max(1, round(opts.minutes * 60.0 / env.world_config.dt))
    learner = TableLearner(opts.epsilon, seed=0)
    start = time.perf_counter()
    for episode in range(opts.train_episodes):
        reward, pucks = run_episode(env, episode, learner, True, learner.rng)
        print(f"train episode {episode}: mean stage reward {reward:+.3f}, {pucks} pucks")
    print(f"trained in {time.perf_counter() - start:.1f} s; {int((learner.count > 0).sum())} "
          "(state, heading) pairs tried")  # fmt: skip
    seeds = range(1000, 1000 + opts.seeds)
    random = [run_episode(env, s, None, False, np.random.default_rng(s)) for s in seeds]
    greedy = [run_episode(env, s, learner, False, np.random.default_rng(s)) for s in seeds]
    env.close()
    for name, results in (("random", random), ("learned table", greedy)):
        rewards, pucks = zip(*results, strict=True)
        print(f"{name:>14}: mean stage reward {np.mean(rewards):+.3f} "
              f"({', '.join(f'{r:+.3f}' for r in rewards)}), pucks {np.mean(pucks):.1f} "
              f"({', '.join(map(str, pucks))})")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
