# Settings of the ROS layer (swarm_contracts/ros/settings.py documents every key).
# Each is also a ROS parameter: arena.<key> on the arena node,
# controller.<key> on a controller node.
arena:
  mode: lockstep          # lockstep | realtime (10 Hz wall clock)
  command_timeout: 5.0    # wall s before a silent robot gets a zero command (keep > 3 s, Fast DDS repair)
  resend_period: 0.5      # wall s before an unanswered observation is re-sent
  startup_timeout: 120.0  # wall s without a new controller matched before giving up
  duration: 0.0           # simulated s to run; 0 = until stopped
  marker_period: 1.0      # simulated s between /world/markers
  status_period: 1.0      # simulated s between /world/status
  standard_topics: true   # also robot_<i>/scan, odom, cmd_vel (realtime), /tf, /diagnostics
  wait_for_controllers: true  # false: tick 0 at once (drive robots through cmd_vel)
  recorders: 0            # recorders to wait for before tick 0
controller:
  policy_in: ""           # learner state to load ("" = fresh)
  policy_out: ""          # learner state to save ("" = never)
  save_period: 60.0       # simulated s between saves; 0 = at exit only
  learning: true
  core: auto              # robot core: auto | compiled (numba) | python (numpy: less memory, slower)
