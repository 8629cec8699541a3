"""The paper's experiments: sweeps, results, figures and the reproduction report.

In-process (no DDS): the world core and the robot core run in the same
process, many worlds per process. See `cli` for the command line.
"""
