# The readings sweep of issue 11: the claims' points under each reading of
# the model alone and under the combination the paper's text supports best.
# Arenas 1-3 at 4, 12 and 28 robots; every method of the head-to-head and of
# the action-space comparison; 5 seeds; the subset's 0.5 h of learning.
# Every learning run is evaluated with its learned and with fresh tables
# (the fresh control); the fixed methods warm up as long.
#
# Each reading's keys are world.yaml / robot.yaml keys. Some are added by the
# readings' own branches (council.clear_vote, avoidance.end, sensor.model,
# physics.push, body_scale): until those are merged, `run` stops at once with
# the unknown key named. Check the values against docs/model.md before a run.
#   python -m swarm_rl.experiments run config/experiments/readings.yaml --out results/readings
#   python -m swarm_rl.experiments report results/readings --output docs/reproduction.md ...
name: readings
description: >-
  The claims' points (arenas 1-3; 4, 12, 28 robots; 5 seeds; 0.5 h of learning)
  under each reading of the model and their combination, learned vs fresh tables.
sweep:
  arenas: [arena1, arena2, arena3]
  robots: [4, 12, 28]
  seeds: {first: 0, count: 5}
protocol:
  learning_hours: 0.5
  evaluation_minutes: 20.0
  curve_window_minutes: 5.0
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
  - name: default
    label: defaults
    description: the project's defaults (docs/model.md).
  - name: clear_heading
    label: clear vote = heading
    description: >-
      "If the state is clear, it responds with a fixed action (recommending its own
      direction)": its own direction read as the robot's heading (keep going).
    robot: {council.clear_vote: heading}
    applies_to: [modular]
  - name: end_clear
    label: action ends when clear
    description: >-
      "C is the interval until the collision is resolved": an avoidance action ends as
      soon as no sensor is blocked (action_time a cap).
    robot: {avoidance.end: clear}
  - name: argos_sensor
    label: ARGoS Krembot sensor
    description: one proximity ray per sensor for range, robots seen by sector (the plugin).
    world: {sensor.model: argos}
  - name: push
    label: robots push
    description: ARGoS's 2D dynamics lets robots push one another.
    world: {physics.push: true}
  - name: footbot_scale
    label: foot-bot body scale
    description: >-
      the plugin's foot-bot-sized body (radius 8.5 cm) with readings scaled to Krembot
      units (divided by 2.6166), in the paper's 1.5 m^2.
    world: {body_scale: 2.6166}
  - name: combined
    label: combination
    description: the readings the text supports best, together.
    robot: {council.clear_vote: heading, avoidance.end: clear}
