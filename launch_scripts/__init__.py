"""Start a whole swarm run; ROS 2 launch files (*.launch.py) for real installs."""
