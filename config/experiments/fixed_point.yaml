# What fixed point costs (issue 16): the readings sweep's points (arenas 1-3;
# 4, 12, 28 robots; 5 seeds; 0.25 h of learning, 10 min of evaluation,
# learned and fresh tables) at the defaults, with the modular learner and
# council in float (`defaults`) and in Q16.16 integer arithmetic
# (`def_fixed`, `ucb.arithmetic: fixed`, docs/model.md). The other methods
# run once, under `defaults`; the claims are judged under each reading.
#   python -m swarm_harness.experiments run config/experiments/fixed_point.yaml --out results/fixed_point
#   python -m swarm_harness.experiments report results/fixed_point --figures docs/img/fixed_point --output docs/reproduction_fixed_point.md
name: fixed_point
description: >-
  The readings sweep's points (arenas 1-3; 4, 12, 28 robots; 5 seeds; 0.25 h of learning
  or warm-up, 10 min of evaluation) at the defaults, the modular learner in float and in
  fixed point, learned vs fresh tables.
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
    label: defaults (float)
    description: The project's defaults; the modular learner in float64.
  - name: def_fixed
    label: defaults + fixed-point learner
    description: >-
      The modular learner and council in Q16.16 integer arithmetic with integer stage
      durations (ms), table-based ln and 1/sqrt(n) and its own PCG32 per robot, as an
      8-bit microcontroller without an FPU runs them (ucb.arithmetic: fixed).
    robot: {ucb.arithmetic: fixed}
    applies_to: [modular]
