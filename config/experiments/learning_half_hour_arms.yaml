# learning_half_hour.yaml again with the three arms (issue 23): every learning method
# at the defaults, arena 1, 8 and 28 robots, 5 seeds, evaluated (20 simulated
# minutes, the paper's) with its learned tables and with fresh (untrained)
# tables from the same world state. Its twin learning_12h.yaml runs the paper's
# 12 h. About 5 minutes of 2 cores.
#   python -m swarm_harness.experiments run config/experiments/learning_half_hour_arms.yaml --out results/learning_half_hour_arms
name: learning_half_hour_arms
description: >-
  Learned vs fresh tables vs the oracle after 0.5 simulated hours of learning (arena 1; 8 and
  28 robots; 5 seeds; every learning method at the defaults).
sweep:
  arenas: [arena1]
  robots: [8, 28]
  seeds: {first: 0, count: 5}
protocol:
  learning_hours: 0.5
  evaluation_minutes: 20.0
  curve_window_minutes: 5.0
execution:
  rows_per_batch: 360
comparisons:
  - name: learners
    title: Learning methods, learned vs fresh tables
    methods: [modular, r_learning, q_learning_ct, r_learning_algorithmic]
