"""The foraging world: arenas, pymunk physics, Krembot sensors, pucks (no rclpy here)."""
