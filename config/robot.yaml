# The robot: foraging, collision avoidance, rewards, learners (swarm_rl.config.RobotConfig).
# Units: m, s, rad; degrees only in keys ending in _deg. The readings of the
# paper behind these numbers: docs/model.md, section "Robot". The tick is the
# world's (world.dt in world.yaml): the robot takes it from the world, as the arena.
foraging:
  collision_radius: 0.04       # m from the body surface (paper Section 5.1)
  cruise_speed: 0.1            # m/s (Krembot top speed 0.25)
  max_angular_speed: 6.5       # rad/s: a Krembot turns 180 deg in 0.48 s (the world clamps at 375 deg/s)
  heading_gain: 10.0           # 1/s: 1 / dt, the heading error closed in one tick where the limit allows
  turn_in_place_deg: 30.0      # larger heading errors: stop and turn
  wander_turn_probability: 0.1 # per tick
  wander_max_turn_deg: 90.0
  wall_spread_deg: 60.0        # back from a wall: 180 +- this
  wall_escape_time: 2.0        # s the escape heading is held
avoidance:
  action_time: 1.5             # s an avoidance action runs before re-deciding
  end: clear                   # time: after action_time | clear: once no sensor is blocked
  collision_ends: foraging     # C ends: clear (first unblocked tick) | foraging (clear and action over)
  dynamic_window_clearance: 0.1  # m: a sector with nothing nearer is free
method:
  name: modular                # a registered method: random | dynamic_window | modular | r_learning | q_learning_ct | r_learning_algorithmic (docs/methods.md)
  state: binary                # modular only: binary | extended
reward:
  kind: delta                  # delta (Eq. 4) | omega (Eq. 3) | ei (a cost)
  alpha: 1.0
  beta: 1.0
  cbar: own                    # the others' collision time estimated by the robot's own C_k
ucb:
  rate: 0.1                    # paper: learning rate 0.1
  exploration: 1.0
  bonus_scale: std             # range (max - min of the rates seen) | std (2 x running std)
  arithmetic: float            # float | fixed: integer Q16.16 learner + council, as firmware/ (docs/model.md)
council:
  sigma: 2.0                   # Algorithm 1
  sigma_unit: deg              # deg (literal) | step (45-degree steps)
  credit: vote                 # arm each learner updates: executed | vote
  clear_vote: sector           # a clear learner votes: sector (its own direction) | heading (keep going)
r_learning:
  alpha: 0.1
  beta: 0.1
  epsilon: 0.1
  myopic: true
q_learning_ct:
  lam: 0.01                    # 1/s, alpha_t = 1 - exp(-lam * tau)
  discount_rate: 0.01          # 1/s
  epsilon: 0.1
