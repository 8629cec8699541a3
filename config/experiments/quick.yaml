# A few minutes on this machine: every figure's methods in all three arenas at
# three robot counts, two seeds, with a short learning phase. It shows that the
# pipeline works, not the paper's results.
name: quick
description: >-
  Smoke-scale version of paper.yaml (15 simulated minutes of learning).
sweep:
  arenas: [arena1, arena2, arena3]
  robots: [4, 20, 36]
  seeds: {first: 0, count: 2}
protocol:
  learning_hours: 0.25
  evaluation_minutes: 5.0
  curve_window_minutes: 2.0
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
  - name: council_sigma
    title: "Council sigma: degrees (literal Algorithm 1) vs 45-degree steps"
    methods: [modular]
    variants:
      - {label: "sigma in degrees"}  # the default (literal) reading
      - {label: "sigma in steps", robot: {council.sigma_unit: step}}
