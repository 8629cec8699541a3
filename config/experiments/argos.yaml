# The claims' points on the paper's own simulator (issue 22): ARGoS3 with the
# Krembot plugin as the world (world.backend: argos, dynamics2d at ARGoS's
# default 10 iterations per tick), every method of the head-to-head and the
# action-space comparisons, arenas 1-3, 4, 12 and 28 robots, 5 seeds, the
# subset's protocol (0.5 simulated hours of learning, 20 minutes of
# evaluation with learned and with fresh tables), the default readings.
# Needs the argos backend (README, "The paper's simulator as the world").
# Each world is an ARGoS worker process; a work item stacks the 5 seeds of a
# run (rows_per_batch), so about 5 processes run at once per work item.
name: argos
description: >-
  The claims' points (arenas 1-3; 4, 12, 28 robots; 5 seeds) run on ARGoS3 with
  the Krembot plugin instead of the pymunk world.
sweep:
  arenas: [arena1, arena2, arena3]
  robots: [4, 12, 28]
  seeds: {first: 0, count: 5}
protocol:
  learning_hours: 0.5
  evaluation_minutes: 20.0
  curve_window_minutes: 5.0
execution:
  rows_per_batch: 140
world:
  backend: argos
  physics.substeps: 10
comparisons:
  - name: methods
    title: Modular vs full-state learners and fixed methods (ARGoS)
    methods: [modular, random, dynamic_window, r_learning, q_learning_ct]
  - name: actions
    title: Vectorial vs algorithmic action spaces (R-learning, ARGoS)
    methods: [r_learning, r_learning_algorithmic]
