"""The arena node: a thin ROS 2 adapter over the world core (`sim_world`).

Everything that imports rclpy or message types on the world's side lives
here; `sim_world` itself never does.
"""
