"""ROS 2 adapters of the robot side: the controller node, the recorder node, conversions.

Everything on the robot's side that imports rclpy or message types lives here;
`swarm_rl` itself never does.
"""
