"""Inspect recorded swarm runs (rosbag2 bags): summary, plots, trajectories."""
