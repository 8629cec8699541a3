"""The robot: foraging behaviour, modular learners and their council, baselines (no rclpy here)."""
