"""The contracts between the world and the robots (issue 14): no simulator, no robot, no rclpy.

Both cores (`sim_world`, `swarm_rl`) and both ROS adapters depend on this package,
and it depends on neither. What belongs here is what the two sides must agree on:

- `types`: the observation, command and event records, the kind and LED codes;
- `configio`: the configuration machinery (strict YAML loading, overrides, CLI flags);
- `seeding`: how one root seed splits into the world's and each robot's streams;
- `fmath`: the CPU-independent math both cores compute with (the same bits on every CPU).

The ROS side of the contracts (names, QoS, node runtime, parameters) lives in
`swarm_contracts.ros`; nothing outside that subpackage imports rclpy or message types.
The test `test/foundation/test_foundation_layers.py` keeps these rules.
"""
