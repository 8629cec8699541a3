# The foraging world: constants shared by every arena, and the three arenas.
# Units: m, s, kg; degrees only in keys ending in _deg. Readings of the paper
# behind these numbers: docs/model.md, section "World".
world:
  dt: 0.1                   # control period, s (10 Hz)
  start_clearance: 0.005    # min gap between robots (and to walls) at the start, m
  body_scale: 1.0           # body and sensor reach x this, readings / this; 2.6165 = ARGoS foot-bot
  physics:
    substeps: 3             # Chipmunk steps per tick; overlap tolerance depends on it
    collision_slop: 0.0005  # m; pymunk's default 0.1 would be 10 cm
    collision_bias: 1.0e-7  # fraction of an overlap left after 1 s
    iterations: 10
    push: true              # true: robots push each other (ARGoS dynamics2d); walls always hold back
    push_depth: 0.002       # with push: held back from a robot only past this overlap, m
  robot:                    # Krembot
    radius: 0.0325
    mass: 0.3
    max_linear: 0.25        # top speed, m/s
    max_turn_rate_deg: 375.0  # a Krembot turns 180 deg in 0.48 s (krembot_sim calibration)
  sensor:
    model: argos            # sector: exact wedges; argos: one ray per sensor + camera LED blobs
    range_min: 0.07         # nominal near limit, from the body surface
    range_max: 0.255        # from the body surface
    half_width_deg: 22.5    # each of the 8 sectors covers +-22.5 deg
    clamp_below_min: false  # false: nearer objects read at their true distance
  pucks:
    count: 20
    radius: 0.05
    pickup_radius: 0.05     # robot centre within this of the puck centre picks it up
    spawn_attempts: 10000

# Square arenas of 1.5 m^2 (side sqrt(1.5) m), origin at the lower-left corner.
arenas:
  arena1:                   # one base in the middle
    side: 1.2247449
    bases:
      - {centre: [0.61237245, 0.61237245], radius: 0.15}
  arena2:                   # one base in a corner, touching both walls
    side: 1.2247449
    bases:
      - {centre: [0.15, 0.15], radius: 0.15}
  arena3:                   # two bases near opposite corners, 0.15 m from the walls
    side: 1.2247449
    bases:
      - {centre: [0.3, 0.3], radius: 0.15}
      - {centre: [0.9247449, 0.9247449], radius: 0.15}
