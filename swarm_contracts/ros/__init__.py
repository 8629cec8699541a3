"""The ROS plumbing both nodes share (issue 14): the arena's and the controllers'.

What belongs here is what the arena node (`sim_world.ros`) and the controller
node (`swarm_rl.ros`) must agree on or would otherwise write twice: topic names
(`names`) and QoS profiles (`topics`), the node runtime (`runtime`, `lifeline`),
ROS parameters generated from the configuration tree (`params`), both nodes'
settings and ros.yaml loading (`settings`), message time stamps (`stamps`) and the
handshake's protocol version (`protocol`). These modules may import rclpy and
message types; they never import `sim_world` or `swarm_rl`.
"""
