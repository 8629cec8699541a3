# Learning-curve probe: does anything change after the subset's half hour of
# learning? Every learning configuration of paper.yaml in arena 1 at the
# highest density (36 robots, where learning matters most), one seed, 2
# simulated hours of learning, 10-minute windows. Its curves (with the
# subset's own 0.5-h curves at every arena and robot count) choose the
# learning phase of config/experiments/subset.yaml.
name: convergence_long
description: >-
  Learning curves over 2 simulated hours of every learning configuration (arena 1, 36 robots).
sweep:
  arenas: [arena1]
  robots: [36]
  seeds: {first: 100, count: 1}
protocol:
  learning_hours: 2.0
  evaluation_minutes: 20.0
  curve_window_minutes: 10.0
execution:
  rows_per_batch: 144
comparisons:
  - name: methods
    title: Modular vs full-state learners
    methods: [modular, r_learning, q_learning_ct]
  - name: rewards
    title: Difference reward (delta) vs self-interest (omega)
    methods: [modular, r_learning]
    rewards: [delta, omega]
  - name: actions
    title: Vectorial vs algorithmic action spaces (R-learning)
    methods: [r_learning, r_learning_algorithmic]
  - name: council_sigma
    title: "Council sigma: degrees vs 45-degree steps"
    methods: [modular]
    variants:
      - {label: "sigma in degrees"}
      - {label: "sigma in steps", robot: {council.sigma_unit: step}}
