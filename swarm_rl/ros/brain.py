"""The controller's brain: one `RobotBatch` over K >= 1 robots, fed one observation at a time.

No rclpy: a `ControllerNode` (one per robot namespace) hands its robot's
observations to `offer` and the arena's runs to `new_run`; what the brain
decides goes out through the callbacks each node attached for its robot
(`attach`), so the brain never holds a node. A process hosting one robot has
a brain of one; ``--robots 0-15`` shares one brain of 16 rows among its 16
nodes (unless ``--no-batch``: 16 brains of one). The rows of a `RobotBatch`
are independent (each row draws from its own robot's stream), so the batch
gives every robot exactly the command it would compute alone, at a fraction
of the cost: the robot core's per-call overhead is paid once per tick, not
once per robot.

Per tick k the brain collects one observation of each of its robots and runs
the core once (`RobotBatch.act`) when all K have arrived (K = 1: at once);
then it hands every robot its command for tick k and a DecisionRecord for
each collision stage that began. If the arena moves on to tick k+1 before
that (a lost observation timed out), the incomplete tick k is dropped and
the brain starts on k+1. An observation of a tick already answered (the
arena re-sends when an answer is late) gets the same command again without
running the robot, so a run stays deterministic.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from swarm_msgs.msg import DecisionRecord, RobotCommand, RobotObservation

from swarm_rl.robot import RobotBatch
from swarm_rl.ros.announcer import ArenaTerms, carried_over
from swarm_rl.ros.conversions import command_message, decision_message, observations_from_messages
from swarm_rl.ros.thinking import Thinking

log = logging.getLogger("controller")


@dataclass
class Outlet:
    """Where one robot's answers go: `reply` (refilled every tick) to `command`, records to
    `decision`."""

    reply: RobotCommand
    command: Callable[[RobotCommand], None]
    decision: Callable[[DecisionRecord], None]


class Brain:
    """One `RobotBatch` for the robots `ids` (rows in that order) with the root seed `seed`.

    `policy_in`/`policy_out` are the batch's learner state files ('' for
    none); `save_period` (simulated s, 0: never) schedules saves to
    `policy_out` during a run; `core` is the robot core's implementation
    (`RobotBatch`'s keyword, the ``controller.core`` setting). The world's dt
    and the arena's geometry come with each run (`new_run`), from the arena's
    announcement.
    """

    def __init__(
        self, config: Any, seed: int, ids: list[int], *, learning: bool,
        policy_in: str = "", policy_out: str = "", save_period: float = 0.0,
        core: str = "auto",
    ) -> None:  # fmt: skip
        self.batch = RobotBatch(
            config, None, [seed] * len(ids), ids, dt=None, learning=learning, core=core
        )
        """The robot core; no geometry and no dt until the arena's run brings them."""
        self.ids, self.policy_out, self.save_period = list(ids), policy_out, save_period
        self.who = f"robot {ids[0]}" if len(ids) == 1 else f"robots {ids[0]}-{ids[-1]}"
        """How the logs name these robots: ``robot 3`` or ``robots 0-15``."""
        self.dt: float | None = None  # the world's tick, s (from the arena, `new_run`)
        self.run = 0  # the arena's run id this brain thinks in (swarm_rl.ros.announcer)
        self.row_of = {robot: row for row, robot in enumerate(ids)}
        self.outlets: list[Outlet | None] = [None] * len(ids)
        self.thinking = Thinking()
        self.stale = 0  # observations of ticks older than the last answered (ignored)
        self._new_run_state()
        if policy_in:
            self.batch.load(policy_in)
            log.info("%s: learner state loaded from %s", self.who, policy_in)

    def _new_run_state(self) -> None:
        self.last: list[RobotCommand | None] = [None] * len(self.ids)
        """Each robot's last answer (its tick: the newest answered), for a re-sent observation."""
        self.pending: dict[int, RobotObservation] = {}
        self.tick = -1  # the tick being collected
        self.next_save = self.save_period

    def attach(
        self, robot: int, reply: RobotCommand,
        command: Callable[[RobotCommand], None], decision: Callable[[DecisionRecord], None],
    ) -> None:  # fmt: skip
        """Send robot `robot`'s commands (in `reply`, refilled) to `command`, records to
        `decision`."""
        self.outlets[self.row_of[robot]] = Outlet(reply, command, decision)

    def offer(self, robot: int, msg: RobotObservation) -> None:
        """Take robot `robot`'s observation `msg`; act for all when its tick is complete."""
        row = self.row_of[robot]
        last = self.last[row]
        if last is not None and msg.tick <= last.tick:
            if msg.tick == last.tick:
                self.outlets[row].command(last)  # a re-sent observation: same answer
            else:
                self.stale += 1
            return
        if msg.tick > self.tick:
            if self.pending:
                log.warning("tick %d dropped: no observation for robots %s", self.tick,
                            sorted(set(self.ids) - set(self.pending)))  # fmt: skip
            self.pending, self.tick = {}, msg.tick
            self._save_on_schedule(msg.tick * self.dt)
        elif msg.tick < self.tick:
            return
        self.pending[robot] = msg
        if len(self.pending) == len(self.ids):
            self._act([self.pending[robot] for robot in self.ids])

    def _save_on_schedule(self, sim_time: float) -> None:
        if self.save_period and sim_time >= self.next_save:
            self.next_save = sim_time + self.save_period
            self.save()  # the state before this tick: what a restart resumes from

    def _act(self, msgs: list[RobotObservation]) -> None:
        self.pending = {}
        observation = observations_from_messages(msgs, self.dt)
        start = time.thread_time()
        command = self.batch.act(observation)
        self.thinking.add(time.thread_time() - start)
        for row, (outlet, msg) in enumerate(zip(self.outlets, msgs, strict=True)):
            self.last[row] = command_message(command, row, self.ids[row], msg, outlet.reply)
            outlet.command(self.last[row])
        if self.batch.decisions is not None:
            for record in self.batch.decisions.records():
                self.outlets[record.row].decision(decision_message(record))

    def new_run(self, run: int, terms: ArenaTerms, *, restarted: bool) -> None:
        """The arena's run `run` (its dt and geometry `terms`); once for all the robots.

        `restarted`: it follows another run (the arena restarted): the old
        run's state goes (the last answers, whose ticks the new run counts up
        to again; the save schedule; the robots' stages, foraging state and
        random streams); what the robots learned stays (`carried_over`).
        ValueError when the robots cannot run at the run's dt (the fixed-point
        learner needs whole ms).
        """
        if run == self.run:
            return  # another of this brain's nodes has already brought it
        batch = carried_over(self.batch) if restarted else self.batch
        batch.dt, batch.geometry = terms.dt, terms.geometry
        self.run, self.dt, self.batch = run, terms.dt, batch
        if restarted:
            self._new_run_state()

    def save(self) -> None:
        """Write the learner (and runtime) state to policy_out, atomically; no-op without one."""
        if not self.policy_out:
            return
        self.batch.save(self.policy_out)  # atomic: persistence.save writes, then renames

    def report(self) -> None:
        """Log the thinking time per tick (`Thinking.report`), naming these robots."""
        self.thinking.report(self.who)
