# One robot's command for one control tick. Published by the robot's
# controller on /robot_<i>/command.

# stamp: simulated time of the observation this command answers, seconds.
# frame_id: the robot's body frame, "robot_<i>/base_link".
std_msgs/Header header

# The tick of the observation this command answers. In lockstep mode the
# world waits for every robot's command with the current tick; a command
# for any other tick is dropped and counted.
uint64 tick

# The robot's index in the world, 0..N-1.
uint32 robot_id

# Body-frame velocity: linear.x in m/s (forward; clamped to the robot's
# top speed, 0.25 m/s for a Krembot), angular.z in rad/s (counter-
# clockwise; clamped to the robot's turn limit). Other components are
# ignored. NaN or inf in a used component drops the command (counted).
geometry_msgs/Twist twist

# What the robot shows on its LEDs from this tick on
# (RobotObservation.LED_*); the other robots see it.
uint8 led_state

# Identifies the running controller that sent this command: a random
# non-zero number drawn when the controller's node starts, the one it
# announced (Announce.sender). Required: a command with sender 0 is
# dropped and counted (no_sender), as are the commands of a sender whose
# announcement the arena refused (refused_sender). Commands for one robot
# from two senders at once mean two controllers run for it; the arena then
# stops the run with an error.
uint64 sender
