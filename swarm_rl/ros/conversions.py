"""Robot-side conversions: observation messages to rows, commands and decisions to messages.

The controller node calls these; they hold no state and touch no rclpy node.
The world side (observation row to message, command message to row) lives in
`sim_world.ros.conversions`.
"""

from __future__ import annotations

import array

import numpy as np
from swarm_msgs.msg import DecisionRecord, RobotCommand, RobotObservation

from swarm_contracts.ros import topics
from swarm_contracts.ros.stamps import stamp
from swarm_contracts.types import Command, Observation
from swarm_rl.records import DecisionRecord as DecisionRecordRow

ACTION_SPACES = {
    "vectorial": DecisionRecord.ACTIONS_VECTORIAL,
    "algorithmic": DecisionRecord.ACTIONS_ALGORITHMIC,
}


def observation_from_message(msg: RobotObservation, dt: float) -> Observation:
    """A RobotObservation as a batch-of-one `Observation` (arrays with one row).

    `dt` is the control period, s: the observation's time is ``tick * dt``
    exactly, as the world computes it (the header stamp is rounded to ns).
    """
    return observations_from_messages([msg], dt)


def observations_from_messages(msgs: list[RobotObservation], dt: float) -> Observation:
    """RobotObservations of one tick as one batch `Observation`, a row per message in order.

    The tick (and time) is the first message's; `dt` as for
    `observation_from_message`.
    """
    first = msgs[0]
    return Observation(
        tick=int(first.tick),
        time=int(first.tick) * dt,
        ranges=np.array([m.scan.ranges for m in msgs], dtype=np.float32).astype(float),
        kinds=np.array([m.kind for m in msgs], dtype=np.uint8),
        neighbour_heading=np.array([m.neighbour_heading for m in msgs], dtype=np.float32).astype(
            float
        ),
        neighbour_state=np.array([m.neighbour_state for m in msgs], dtype=np.uint8),
        pose=np.array([[m.pose.x, m.pose.y, m.pose.theta] for m in msgs], dtype=float),
        carrying=np.array([m.carrying for m in msgs], dtype=bool),
    )


def command_message(
    command: Command, row: int, robot: int, observation: RobotObservation,
    out: RobotCommand | None = None,
) -> RobotCommand:  # fmt: skip
    """Row `row` of `command` as robot `robot`'s answer to `observation` (filling `out`)."""
    msg = out if out is not None else RobotCommand()
    msg.header.stamp = observation.header.stamp
    msg.header.frame_id = topics.frame_id(robot)
    msg.tick = observation.tick
    msg.robot_id = robot
    msg.twist.linear.x = float(command.linear[row])
    msg.twist.angular.z = float(command.angular[row])
    msg.led_state = int(command.led[row])
    return msg


def decision_message(record: DecisionRecordRow) -> DecisionRecord:
    """One stage's `swarm_rl.records.DecisionRecord` as a DecisionRecord message.

    NaN previous-stage values (stage 0) go out as NaN with ``previous_valid``
    false, as the message documents.
    """
    msg = DecisionRecord()
    msg.header.stamp = stamp(record.time)
    msg.header.frame_id = topics.frame_id(record.robot_id)
    msg.tick = record.tick
    msg.robot_id = record.robot_id
    msg.stage = record.stage
    msg.method = record.method
    msg.action_space = ACTION_SPACES[record.action_space]
    msg.sensor_state = np.asarray(record.sensor_state, dtype=np.uint8)
    msg.full_state = record.full_state
    msg.votes = np.asarray(record.votes, dtype=np.uint8)
    msg.distribution = array.array("f", record.distribution)
    msg.action = record.action
    msg.robots_in_collision = record.robots_in_collision
    msg.learning = record.learning
    msg.previous_valid = record.previous_valid
    msg.previous_collision_time = record.previous_collision_time
    msg.previous_productive_time = record.previous_productive_time
    msg.previous_reward = record.previous_reward
    return msg
