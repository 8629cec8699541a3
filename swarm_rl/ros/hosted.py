"""Several robots in one process, their brains batched: one `RobotBatch.act` per tick for all.

Each hosted robot keeps its own node, namespace, subscription and
publishers (to the arena and the recorder nothing differs from one process
per robot); only the thinking is shared. The rows of a `RobotBatch` are
independent (each row draws from its own robot's stream), so the batch
gives every robot exactly the command it would compute alone, at a fraction
of the cost: the robot core's per-call overhead is paid once per tick, not
once per robot.

The batch acts when every hosted robot has its observation of tick k. If the
arena moves on to tick k+1 before that (a lost observation timed out), the
incomplete tick k is dropped and the batch starts on k+1.
"""

from __future__ import annotations

import logging
import time
from typing import Any

from swarm_msgs.msg import RobotObservation

from swarm_rl.robot import RobotBatch
from swarm_rl.ros.announcer import ArenaTerms, carried_over
from swarm_rl.ros.conversions import command_message, decision_message, observations_from_messages
from swarm_rl.ros.thinking import Thinking

log = logging.getLogger("controller")


class SharedBrain:
    """One `RobotBatch` for the robots `ids` (rows in that order), fed by their nodes.

    `nodes[row]` must provide ``publish_answer(msg)`` and
    ``publish_decision(msg)``; `policy_in`/`policy_out` are the batch's learner
    state files ('' for none). The world's dt and the arena's geometry come
    with each run (`new_run`), from the arena's announcement.
    """

    def __init__(
        self, config: Any, seed: int, ids: list[int], *,
        learning: bool, policy_in: str = "", policy_out: str = "", core: str = "auto",
    ) -> None:  # fmt: skip
        self.brain = RobotBatch(config, None, [seed] * len(ids), ids, learning=learning, core=core)
        self.ids, self.policy_out = ids, policy_out
        self.dt: float | None = None  # the world's tick, s (from the arena, `new_run`)
        self.row_of = {robot: row for row, robot in enumerate(ids)}
        self.nodes: list[Any] = [None] * len(ids)
        self.pending: dict[int, RobotObservation] = {}
        self.tick = -1
        self.run = 0  # the arena's run id of the last restart (swarm_rl.ros.announcer)
        self.thinking = Thinking()
        if policy_in:
            self.brain.load(policy_in)
            log.info("robots %s: learner state loaded from %s", ids, policy_in)

    def offer(self, robot: int, msg: RobotObservation) -> None:
        """Take robot `robot`'s new observation; act for all when the tick is complete."""
        if msg.tick > self.tick:
            if self.pending:
                log.warning("tick %d dropped: no observation for robots %s", self.tick,
                            sorted(set(self.ids) - set(self.pending)))  # fmt: skip
            self.pending, self.tick = {}, msg.tick
        elif msg.tick < self.tick:
            return
        self.pending[robot] = msg
        if len(self.pending) < len(self.ids):
            return
        msgs = [self.pending[robot] for robot in self.ids]
        self.pending = {}
        observation = observations_from_messages(msgs, self.dt)
        start = time.thread_time()
        command = self.brain.act(observation)
        self.thinking.add(time.thread_time() - start)
        for row, (node, msg) in enumerate(zip(self.nodes, msgs, strict=True)):
            node.publish_answer(command_message(command, row, self.ids[row], msg, node.reply))
        if self.brain.decisions is not None:
            for record in self.brain.decisions.records():
                self.nodes[record.row].publish_decision(decision_message(record))

    def new_run(self, run: int, terms: ArenaTerms, *, restarted: bool) -> None:
        """The arena's run `run` (its dt and geometry `terms`), once for all the nodes.

        `restarted`: it follows another run (the arena restarted), so the
        learned tables are kept and the rest is dropped.
        """
        if run == self.run:
            return
        self.run, self.dt = run, terms.dt
        if restarted:
            self.pending, self.tick = {}, -1
            self.brain = carried_over(self.brain)
        self.brain.geometry = terms.geometry

    def save(self) -> None:
        """Write the batch's learner (and runtime) state to policy_out, atomically."""
        if not self.policy_out:
            return
        self.brain.save(self.policy_out)  # atomic: persistence.save writes, then renames
