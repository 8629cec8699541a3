"""An outside client: standard message types only (no swarm_msgs, no project code).

Run by test/ros/test_ros_standard.py against an arena in real-time mode: it
waits for robot_0's scan, odometry and /tf, turns robot 0 and drives it
through robot_0/cmd_vel, and prints what it saw as one JSON line.
"""

import json
import math
import sys
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, qos_profile_sensor_data
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

rclpy.init()
node = Node("outside_client")
seen = {"scan": [], "odom": [], "tf": [], "static": [], "diagnostics": []}
node.create_subscription(LaserScan, "robot_0/scan", seen["scan"].append, qos_profile_sensor_data)
node.create_subscription(Odometry, "robot_0/odom", seen["odom"].append, 10)
node.create_subscription(TFMessage, "/tf", seen["tf"].append, 100)
latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
node.create_subscription(TFMessage, "/tf_static", seen["static"].append, latched)
node.create_subscription(DiagnosticArray, "/diagnostics", seen["diagnostics"].append, 10)
cmd = node.create_publisher(Twist, "robot_0/cmd_vel", 10)


def spin(seconds, twist=None):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if twist is not None:
            cmd.publish(twist)
        rclpy.spin_once(node, timeout_sec=0.05)


def pose(msg):
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    return p.x, p.y, 2 * math.atan2(q.z, q.w)


deadline = time.monotonic() + 60
while not (seen["odom"] and seen["scan"] and seen["tf"]) and time.monotonic() < deadline:
    rclpy.spin_once(node, timeout_sec=0.1)
spin(1.0)
out = {"start": pose(seen["odom"][-1])}
turn = Twist()
turn.angular.z = 0.8
spin(1.5, turn)
out["turned"] = pose(seen["odom"][-1])
out["turn_rate"] = seen["odom"][-1].twist.twist.angular.z
spin(0.6)  # cmd_vel stops: the robot stops after arena.command_timeout
out["after_turn"] = pose(seen["odom"][-1])
drive = Twist()
drive.linear.x = 0.1
spin(1.5, drive)
out["speed"] = seen["odom"][-1].twist.twist.linear.x
out["driven"] = pose(seen["odom"][-1])
scan = seen["scan"][-1]
out["scan"] = {
    "frame": scan.header.frame_id,
    "n": len(scan.ranges),
    "min": scan.range_min,
    "max": scan.range_max,
    "angle_increment": scan.angle_increment,
    "ranges": [r for r in scan.ranges],
}
odom = seen["odom"][-1]
out["odom_frames"] = [odom.header.frame_id, odom.child_frame_id]
last = seen["tf"][-1].transforms
out["tf"] = [[t.header.frame_id, t.child_frame_id] for t in last]
t0 = last[0].transform
out["tf_pose"] = [t0.translation.x, t0.translation.y, 2 * math.atan2(t0.rotation.z, t0.rotation.w)]
out["tf_stamp"] = [last[0].header.stamp.sec, last[0].header.stamp.nanosec]
out["odom_stamp"] = [odom.header.stamp.sec, odom.header.stamp.nanosec]
out["static"] = [[t.header.frame_id, t.child_frame_id] for m in seen["static"] for t in
                 m.transforms]  # fmt: skip
out["diagnostics"] = [{kv.key: kv.value for kv in m.status[0].values} for m in seen["diagnostics"]]
ours = ("swarm_msgs", "sim_world", "swarm_rl")
out["modules"] = sorted(m for m in sys.modules if m.split(".")[0] in ours)
print(json.dumps(out))
node.destroy_node()
rclpy.shutdown()
