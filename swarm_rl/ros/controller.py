"""The controller node: one robot's brain behind ROS 2 topics.

``ros2 run swarm_rl controller --ros-args -r __ns:=/robot_3 -p seed:=7``

The robot is chosen by the namespace (``/robot_<i>``) or the ``robot_id``
parameter. Every robot setting is a read-only parameter ``robot.<key>``
(method: ``robot.method.name``, reward: ``robot.reward.kind``, ...) and the
node's own settings ``controller.<key>`` (learning, policy_in, policy_out,
save_period), generated from the configuration classes. The robot takes
simulated time from each observation (its tick times the control period),
so a controller does not subscribe to ``/clock``: a lockstep tick wakes it
once, for its observation. ROS's own ``use_sim_time`` (off by default) makes
the node's clock follow ``/clock`` when asked, e.g. for log times; it changes
no decision.

Everything the robot knows of the world comes with the arena's announcement
of its run (`swarm_rl.ros.announcer.arena_terms`): the world's tick (dt), the
arena's geometry (side, bases) and its robot ids, never a world.yaml of the
controller's own. A controller whose robot is not among the arena's refuses
the run (one line, exit 2): a typo in ``--robot-id`` stops it at the first
announcement.

The node is a thin adapter over a brain (`swarm_rl.ros.brain.Brain`, no
rclpy): it hands the brain its robot's observations and the arena's runs,
and publishes the commands and DecisionRecords the brain hands back for its
robot. A brain holds a `RobotBatch` of K >= 1 robots and acts when the
observations of all K have arrived; a re-sent observation of a tick already
answered gets the same command again. One robot per process: a brain of one.
``--robots 0-15`` hosts several robots in one process, one node each, all on
one executor, sharing one brain of 16 (``--no-batch``: a brain of one each).
"""

from __future__ import annotations

import json
import logging
import secrets
from pathlib import Path
from typing import Any

from rclpy.exceptions import NameValidationException
from rclpy.node import Node
from swarm_msgs.msg import Announce, DecisionRecord, RobotCommand, RobotObservation

from swarm_contracts.configio import ConfigError, with_overrides
from swarm_contracts.ros import params, runtime, topics
from swarm_contracts.ros.settings import ControllerNodeConfig, load_ros_config
from swarm_rl import compiled
from swarm_rl.config import (
    RobotConfig,
    add_shortcut_arguments,
    load_robot_config,
    robot_overrides,
)
from swarm_rl.robot import ArenaGeometry
from swarm_rl.ros.announcer import Announcer, arena_terms
from swarm_rl.ros.brain import Brain

log = logging.getLogger("controller")


class ControllerNode(Node):
    """One robot: observation in, command (and decision records) out.

    `robot` is the robot's id (None: from the namespace), `seed` the run's
    root seed, `config`/`settings` the defaults of the robot's and the node's
    parameters (the world's dt, the arena's geometry and robots come with
    the arena's run, `new_run`). With `own_brain` the node thinks in a brain
    of one of its own; without, `build` gives it the brain it shares with
    other nodes (`think_in`).
    """

    def __init__(
        self,
        robot: int | None,
        seed: int,
        config: RobotConfig,
        settings: ControllerNodeConfig,
        namespace: str | None = None,
        own_brain: bool = True,
    ) -> None:
        super().__init__("controller", namespace=namespace)
        self.robot = self._robot_id(robot)
        self.seed = self._declare("seed", seed, "Root seed of the run.")
        self.config = params.configure(self, config, "robot.")
        self.settings = params.configure(self, settings, "controller.")
        self.dt: float | None = None
        """The world's tick, s, from the arena's announcement (None until one is heard)."""
        self.geometry: ArenaGeometry | None = None
        """The arena's side and bases, from the same announcement."""
        self.refusal = ""
        """Why this node refused the arena's run ('' while it has not): it then exits 2."""
        self.on_refusal: Any = lambda reason: None  # main: stop the process, naming why
        self.early = 0  # observations heard before the arena's announcement (dropped)
        # the kernels loaded before the robot announces itself: its first tick is answered
        # at once (loading them takes ~1.5 s of CPU, 36 processes on 2 cores ~30 s)
        compiled.warm_up(self.settings.core, fixed=self.config.ucb.arithmetic == "fixed")
        ns = topics.namespace(self.robot)
        self.cmd_pub = self.create_publisher(RobotCommand, f"{ns}/command", topics.LOCKSTEP)
        self.decision_pub = self.create_publisher(DecisionRecord, f"{ns}/decision", topics.RECORDS)
        self.create_subscription(
            RobotObservation, f"{ns}/observation", self.on_observation, topics.LOCKSTEP
        )
        # refilled every tick (publish copies it out); `sender` tells this running
        # controller from any other one started for the same robot
        self.reply = RobotCommand(sender=secrets.randbits(63) | 1)
        self.brain: Brain | None = None
        """What this robot thinks in (with others, when hosted); see the module docstring."""
        if own_brain:
            self.think_in(Brain(
                self.config, self.seed, [self.robot], learning=self.settings.learning,
                policy_in=self.settings.policy_in, policy_out=self.settings.policy_out,
                save_period=self.settings.save_period, core=self.settings.core,
            ))  # fmt: skip
        # the handshake: who this is, for the arena and the recorder (swarm_rl.ros.announcer)
        self.announcer = Announcer(
            self, Announce.ROLE_CONTROLLER, [self.robot], self.reply.sender,
            publishes=[f"{ns}/command", f"{ns}/decision"], on_run=self.new_run,
            settings=json.dumps(self.config.model_dump(mode="json")),
        )  # fmt: skip

    def think_in(self, brain: Brain) -> None:
        """Think in `brain` (its robots include this one); its answers for this robot go out here.

        The brain holds no node: it calls this node's publishers for this robot.
        """
        self.brain = brain
        brain.attach(self.robot, self.reply, self.cmd_pub.publish, self.decision_pub.publish)

    def new_run(self, previous: int, msg: Announce) -> bool:
        """A new run id from the arena (`msg`); False when this node refuses the run.

        The run's dt, arena geometry and robot ids are the arena's
        (`arena_terms`); a run without this node's robot, or of a dt the
        robot cannot run at (`Brain.new_run`), is refused (`refusal`, exit 2).
        After another run id, the arena was restarted: the brain drops the
        old run's state and keeps what it learned (`Brain.new_run`). Then the
        node announces itself for the new run.
        """
        try:
            terms = arena_terms(msg)
            if problem := terms.robot_error(self.robot):
                raise ValueError(f"the arena {msg.node}: {problem}")
            self.brain.new_run(msg.run, terms, restarted=bool(previous))
        except ValueError as error:
            self.refusal = f"controller: robot {self.robot}: {error}"
            log.error("%s", self.refusal)
            self.on_refusal(self.refusal)
            return False
        self.dt, self.geometry = terms.dt, terms.geometry
        if previous:
            log.info("robot %d: new run %016x (the arena restarted): its state reset, the "
                     "learned tables kept", self.robot, msg.run)  # fmt: skip
        return True

    def _declare(self, name: str, default: Any, description: str) -> Any:
        return params.scalar(self, name, default, description)

    def _robot_id(self, given: int | None) -> int:
        from_ns = topics.robot_from_namespace(self.get_namespace())
        if from_ns is not None and from_ns >= 2**31:  # issue 25: it overflowed in rclpy
            raise ConfigError(f"controller: namespace {self.get_namespace()}: robot ids are "
                              f"below 2^31 (the messages' uint32, a parameter's int)")  # fmt: skip
        default = given if given is not None else (from_ns if from_ns is not None else -1)
        robot = self._declare("robot_id", default, "This robot's id (default: from /robot_<i>).")
        if robot < 0:
            raise ConfigError(
                "controller: no robot id: run it in a namespace /robot_<i> "
                "(--ros-args -r __ns:=/robot_3) or set -p robot_id:=3"
            )
        if from_ns is not None and from_ns != robot:
            raise ConfigError(f"controller: robot_id {robot} contradicts namespace {from_ns}")
        return robot

    def on_observation(self, msg: RobotObservation) -> None:
        """Hand one observation to the brain (see the module docstring)."""
        if msg.robot_id != self.robot:
            log.warning("robot %d: observation for robot %d ignored", self.robot, msg.robot_id)
            return
        if self.dt is None:  # only without the handshake (arena.wait_for_controllers: false)
            self.early += 1
            if self.early == 1:
                log.warning("robot %d: observations before the arena's announcement of its run "
                            "(its dt and geometry) are dropped", self.robot)  # fmt: skip
            return
        self.brain.offer(self.robot, msg)


def parse_ids(text: str) -> list[int]:
    """Robot ids from ``"3"``, ``"0-15"`` or ``"0,2,5-7"``."""
    ids: list[int] = []
    for part in text.split(","):
        low, _, high = part.partition("-")
        try:
            first, last = int(low), int(high or low)
        except ValueError:
            raise ValueError(f"robot ids: {text!r} is not like 3, 0-15 or 0,2,5-7") from None
        if last < first:  # issue 25: "3-1" gave "min() arg is an empty sequence"
            raise ValueError(
                f"robot ids: {part!r} in {text!r} runs backwards (write {last}-{first})"
            )
        ids.extend(range(first, last + 1))
    if len(set(ids)) != len(ids) or min(ids) < 0:
        raise ValueError(f"robot ids: {text!r} repeats an id or has a negative one")
    return ids


def _options(own: list[str]) -> Any:
    parser = runtime.parser("controller", "One robot's (or several robots') controller node.")
    parser.add_argument("--robot-id", type=int, help="this robot's id (default: namespace)")
    parser.add_argument("--robots", help="host several robots in one process: 0-15, 0,2,5-7")
    parser.add_argument("--seed", type=int, default=0, help="root seed of the run (default 0)")
    parser.add_argument("--robot-config", type=Path, help="robot.yaml (default: packaged)")
    parser.add_argument("--ros-config", type=Path, help="ros.yaml (default: packaged)")
    add_shortcut_arguments(parser)  # --method, --reward, --arithmetic (config.SHORTCUTS)
    parser.add_argument("--learning", choices=("on", "off"), help="overrides controller.learning")
    parser.add_argument("--policy-in", help="learner state to load; {robot} is replaced by the id")
    parser.add_argument("--policy-out", help="learner state to save; {robot} as for --policy-in")
    parser.add_argument(
        "--no-batch", action="store_true",
        help="hosted robots think one by one (default: one batched brain, {robot} = first-last)",
    )  # fmt: skip
    options = parser.parse_args(own)
    if options.robot_id is not None and options.robot_id < 0:  # issue 25: it was a traceback
        parser.error(f"--robot-id {options.robot_id}: a robot id is 0 or more")
    return parser, options


def _settings_for(settings: ControllerNodeConfig, options: Any, robot: int):
    given = {
        "learning": None if options.learning is None else options.learning == "on",
        "policy_in": options.policy_in and options.policy_in.format(robot=robot),
        "policy_out": options.policy_out and options.policy_out.format(robot=robot),
    }
    return with_overrides(settings, {k: v for k, v in given.items() if v is not None})


def build(options: Any) -> list[ControllerNode]:
    """The nodes the options ask for; hosted robots share one brain unless --no-batch."""
    config = with_overrides(load_robot_config(options.robot_config), robot_overrides(options))
    settings = load_ros_config(options.ros_config).controller
    hosted = parse_ids(options.robots) if options.robots else [options.robot_id]
    batch = len(hosted) > 1 and not options.no_batch
    nodes = []
    for robot in hosted:
        ns = None if robot is None else topics.namespace(robot)
        node_settings = _settings_for(settings, options, -1 if robot is None else robot)
        nodes.append(ControllerNode(
            robot, options.seed, config, node_settings, ns, own_brain=not batch,
        ))  # fmt: skip
    if batch:
        first = nodes[0]
        span = f"{hosted[0]}-{hosted[-1]}"
        brain = Brain(
            first.config, first.seed, hosted, learning=first.settings.learning,
            core=first.settings.core,
            policy_in=(options.policy_in or "").format(robot=span),
            policy_out=(options.policy_out or "").format(robot=span),
            save_period=first.settings.save_period,
        )  # fmt: skip
        for node in nodes:
            node.think_in(brain)
    return nodes


def main(args: list[str] | None = None) -> None:
    """Entry point of ``ros2 run swarm_rl controller``; exits 2 on a configuration error."""
    own, _ = runtime.start(args, "controller")
    _, options = _options(own)
    stop = runtime.StopFlag().install()
    executor = runtime.make_executor()
    try:
        nodes = build(options)
    except (ConfigError, ValueError, OSError, NameValidationException) as error:
        log.error("%s", " ".join(str(error).split()))  # rclpy's name errors span lines
        runtime.finish(executor, 2)
        raise SystemExit(2) from None
    for node in nodes:
        node.on_refusal = stop.set
        executor.add_node(node)
    log.info("robots %s ready (%s)", [n.robot for n in nodes], nodes[0].config.method.name)
    try:
        runtime.spin(executor, stop)
    finally:
        brains = list({id(node.brain): node.brain for node in nodes}.values())  # each once
        for brain in brains:
            brain.report()
            brain.save()
        for node in nodes:
            node.destroy_node()
        code = 2 if any(node.refusal for node in nodes) else 0
        runtime.finish(executor, code)
    if code:
        raise SystemExit(code)


if __name__ == "__main__":
    main()
