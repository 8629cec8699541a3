# What learning adds after the paper's 12 simulated hours (issue 11): every
# learning method at the defaults, arena 1, 8 and 28 robots, 3 seeds, evaluated
# (20 simulated minutes) with its learned tables and with fresh (untrained)
# tables from the same world state; learning curves in 30-minute windows. Its
# twin learning_half_hour.yaml stops after 0.5 h. About 20 minutes of 2 cores.
#   python -m swarm_harness.experiments run config/experiments/learning_12h.yaml --out results/learning_12h
name: learning_12h
description: >-
  Learned vs fresh tables after the paper's 12 simulated hours of learning (arena 1;
  8 and 28 robots; 3 seeds; every learning method at the defaults).
sweep:
  arenas: [arena1]
  robots: [8, 28]
  seeds: {first: 0, count: 3}
protocol:
  learning_hours: 12.0
  evaluation_minutes: 20.0
  curve_window_minutes: 30.0
execution:
  rows_per_batch: 360
comparisons:
  - name: learners
    title: Learning methods, learned vs fresh tables
    methods: [modular, r_learning, q_learning_ct, r_learning_algorithmic]
