# What one robot senses at one control tick. Published by the world on
# /robot_<i>/observation; one message per robot per tick.
#
# Frames: the arena frame has its origin at the arena's lower-left corner,
# x to the right, y up, metres. Angles are radians, counter-clockwise.

# Values of `kind`.
uint8 KIND_NONE = 0
uint8 KIND_ROBOT = 1
uint8 KIND_WALL = 2

# Values of `neighbour_state` and of RobotCommand.led_state: what a Krembot
# shows on its LEDs, which the other robots can see.
uint8 LED_OFF = 0
uint8 LED_SEARCHING = 1
uint8 LED_CARRYING = 2
uint8 LED_AVOIDING = 3

# stamp: simulated time at the start of the tick (tick * dt), seconds.
# frame_id: the robot's body frame, "robot_<i>/base_link".
std_msgs/Header header

# Control tick this observation belongs to (0, 1, 2, ...). The robot's
# command for this tick must carry the same number.
uint64 tick

# The robot's index in the world, 0..N-1.
uint32 robot_id

# The 8 sector range sensors. angle_min = 0 (straight ahead),
# angle_increment = pi/4 (counter-clockwise), range_min and range_max in
# metres from the robot's body surface. ranges[i] is the distance, metres,
# from the body surface to the nearest object in sector i (i*45 deg +- 22.5
# deg); +inf when nothing is within range_max. intensities is empty.
sensor_msgs/LaserScan scan

# Per sensor: the kind of the nearest object (KIND_*).
uint8[8] kind

# Per sensor: heading of the sensed robot relative to this robot's
# heading, radians in (-pi, pi]; NaN where kind != KIND_ROBOT.
float32[8] neighbour_heading

# Per sensor: the LED state of the sensed robot (LED_*); LED_OFF where
# kind != KIND_ROBOT.
uint8[8] neighbour_state

# The robot's own pose in the arena frame: x, y in metres, theta in
# radians (heading, counter-clockwise from +x).
geometry_msgs/Pose2D pose

# True while the robot carries a puck.
bool carrying
