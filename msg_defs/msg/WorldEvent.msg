# Something that happened in the world during one tick.

# Values of `type`.
uint8 PUCK_PICKED_UP = 1
uint8 PUCK_DELIVERED = 2

# One of PUCK_*.
uint8 type

# The tick during which it happened, and the simulated time at the end of
# that tick, seconds.
uint64 tick
builtin_interfaces/Time stamp

# The robot that picked up or delivered the puck, 0..N-1.
uint32 robot_id

# Where: the robot's position in the arena frame, metres (z = 0).
geometry_msgs/Point position

# The home base the puck was dropped in (0-based index into the arena's
# bases); -1 for a pickup.
int32 base
