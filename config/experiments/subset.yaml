# A subset of paper.yaml that fits in about 50 minutes of this 2-core
# machine: every arena, robot count, method and reward of the paper's
# figures (and the council's sigma in degrees and in steps), but 10 seeds
# instead of 20 and 0.5 simulated hours of learning instead of 12 (seeds 0-1
# were run first, seeds 2-9 added later by resuming). Why the
# shorter phase: the learning curves (this subset's own, every arena and
# robot count, 5-minute windows; and config/experiments/convergence_long.yaml,
# 2 hours at 36 robots) stay flat within noise after the first windows for
# every vectorial learner; R-learning with algorithmic actions is the
# exception (it gets worse while it learns, for about an hour at 36 robots),
# see docs/reproduction.md.
# The evaluation phase is the paper's: 20 simulated minutes, learning off.
# Extend it (sweeps resume) with e.g. --sweep.seeds.count 20; the paper's
# full protocol is paper.yaml.
name: subset
description: >-
  paper.yaml with 10 seeds and 0.5 simulated hours of learning (all arenas,
  robot counts, methods and rewards).
sweep:
  arenas: [arena1, arena2, arena3]
  robots: [4, 8, 12, 16, 20, 24, 28, 32, 36]
  seeds: {first: 0, count: 10}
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
  - name: council_sigma
    title: "Council sigma: degrees (literal Algorithm 1) vs 45-degree steps"
    methods: [modular]
    variants:
      - {label: "sigma in degrees"}  # the default (literal) reading
      - {label: "sigma in steps", robot: {council.sigma_unit: step}}
