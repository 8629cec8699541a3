# The readings sweep of issue 11: the claims' points under each reading of the
# model the paper leaves open, alone and combined, every learning run evaluated
# with its learned and with fresh (untrained) tables from the same world state.
#
# Readings (docs/model.md, "The readings that decide the claims"):
# - `defaults`: the readings the paper's text and physics support best, which
#   are this project's defaults (no overrides): the ARGoS-Krembot sensor model,
#   robots that push, the Krembot's calibrated turning, actions that end once
#   the robot is clear, each learner credited for its own vote, a robust
#   (2 x std) bonus scale; a clear learner votes for its sensor's direction.
# - `previous`: the project's earlier defaults, before issue 11.
# - `prev_*`: one reading changed on top of `previous`, alone (its effect).
# - `def_*`: an alternative on top of the defaults.
# Readings that concern only the modular method say so (`applies_to`); the
# other methods then run their base reading's runs (shared, run once).
#
# Protocol: 0.25 simulated hours of learning (every method warms up as long),
# then 10 simulated minutes of evaluation, learned and fresh. Shorter than the
# paper's 12 h / 20 min so that 10 readings x 8 lines x 3 arenas x 3 counts x
# 5 seeds fit in about half an hour of 2 cores; config/experiments/learning.yaml
# measures what 0.5 h and 12 h of learning add.
#   python -m swarm_harness.experiments run config/experiments/readings.yaml --out results/readings
#   python -m swarm_harness.experiments plots results/readings --figures docs/img --reading defaults --reading previous --reading def_clear_heading
#   python -m swarm_harness.experiments report results/readings --figures docs/img --output docs/reproduction.md \
#       --probe results/learning_half_hour --probe results/learning_12h --notes docs/claim_causes.yaml
name: readings
description: >-
  The claims' points (arenas 1-3; 4, 12, 28 robots; 5 seeds; 0.25 h of learning or
  warm-up, 10 min of evaluation) under each reading of the model alone and combined,
  learned vs fresh tables.
sweep:
  arenas: [arena1, arena2, arena3]
  robots: [4, 12, 28]
  seeds: {first: 0, count: 5}
protocol:
  learning_hours: 0.25
  evaluation_minutes: 10.0
  curve_window_minutes: 2.5
execution:
  rows_per_batch: 360
comparisons:
  - name: methods
    title: Modular vs full-state learners and fixed methods
    methods: [modular, random, dynamic_window, r_learning, q_learning_ct]
  - name: rewards
    title: Difference reward (delta) vs self-interest (omega)
    methods: [modular, r_learning]
    rewards: [delta, omega]
  - name: actions
    title: Vectorial vs algorithmic action spaces (R-learning)
    methods: [r_learning, r_learning_algorithmic]
readings:
  - name: defaults
    label: defaults (the text's readings)
    description: >-
      The project's defaults: argos sensor, push, Krembot turning, action ends when clear,
      credit to each learner's own vote, 2 x std bonus scale, clear vote = sensor direction.
  - name: previous
    label: previous defaults
    description: >-
      The defaults before issue 11: sector sensor, no pushing, 180 deg/s turning (gain 4,
      3 rad/s), 1.5 s actions, credit to the executed action, min-max bonus scale.
    world: {sensor.model: sector, physics.push: false, robot.max_turn_rate_deg: 180.0}
    robot:
      avoidance.end: time
      avoidance.collision_ends: clear
      foraging.heading_gain: 4.0
      foraging.max_angular_speed: 3.0
      council.credit: executed
      ucb.bonus_scale: range
  - name: prev_end_clear
    label: previous + action ends when clear
    description: >-
      "the interval until the collision is resolved": an avoidance action ends as soon as
      no sensor is blocked (1.5 s at most), so P starts when the robot forages again.
    base: previous
    robot: {avoidance.end: clear}
  - name: prev_c_foraging
    label: previous + C until foraging resumes
    description: >-
      P is the time "free to engage in productive foraging": with 1.5 s actions, the rest
      of the manoeuvre after the robot is clear counts in C, not in P.
    base: previous
    robot: {avoidance.collision_ends: foraging}
  - name: prev_turning
    label: previous + Krembot turning
    description: >-
      The Krembot turns 180 deg in 0.48 s (375 deg/s): world limit 375 deg/s, controller
      gain 1/dt = 10 /s and 6.5 rad/s.
    base: previous
    world: {robot.max_turn_rate_deg: 375.0}
    robot: {foraging.heading_gain: 10.0, foraging.max_angular_speed: 6.5}
  - name: prev_argos
    label: previous + ARGoS-Krembot sensor
    description: one proximity ray per sensor for range, robots seen by camera blobs per sector.
    base: previous
    world: {sensor.model: argos}
  - name: prev_push
    label: previous + robots push
    description: ARGoS's 2D dynamics lets robots push one another (to a 2 mm overlap).
    base: previous
    world: {physics.push: true}
  - name: prev_credit_vote
    label: previous + credit to own vote
    description: >-
      "passes the reward to all independent learners---with no credit assignment": each
      bandit updates the arm it chose (its vote), not the executed action.
    base: previous
    robot: {council.credit: vote}
    applies_to: [modular]
  - name: prev_bonus_std
    label: previous + 2 x std bonus scale
    description: the UCB1 bonus scaled by twice the running std of the rates, not their range.
    base: previous
    robot: {ucb.bonus_scale: std}
    applies_to: [modular]
  - name: prev_clear_heading
    label: previous + clear vote = heading
    description: >-
      "If the state is clear, it responds with a fixed action (recommending its own
      direction)": its own direction read as the robot's heading (keep going).
    base: previous
    robot: {council.clear_vote: heading}
    applies_to: [modular]
  - name: def_clear_heading
    label: defaults + clear vote = heading
    description: the defaults, with a clear learner voting for the robot's heading.
    robot: {council.clear_vote: heading}
    applies_to: [modular]
  - name: def_footbot
    label: defaults + foot-bot body scale
    description: >-
      The plugin's foot-bot-sized body (radius 8.5 cm) with readings scaled to Krembot
      units, in the paper's 1.5 m^2 (if its arenas were built in the simulator's metres).
    world: {body_scale: 2.6165}
