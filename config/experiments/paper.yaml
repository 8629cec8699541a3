# The paper's full protocol (Section 5): 3 arenas x 4..36 robots x 20 seeds,
# 12 simulated hours of learning, then 20 simulated minutes of evaluation with
# learning off; non-learning methods run the evaluation only.
# 7 learning configurations + 2 baselines: 3,780 learning runs (about 33 billion
# robot-steps) and 1,080 evaluation-only runs. Far more than one 2-core
# machine can do in a session: run it on a Dask cluster with
#   python -m swarm_harness.experiments run config/experiments/paper.yaml \
#       --out results/paper --scheduler tcp://HOST:8786
name: paper
description: >-
  The paper's protocol: every method and reward of its nine figures, plus the
  council's sigma read in degrees (Algorithm 1, literal) and in 45-degree steps.
sweep:
  arenas: [arena1, arena2, arena3]
  robots: [4, 8, 12, 16, 20, 24, 28, 32, 36]
  seeds: {first: 0, count: 20}
protocol:
  learning_hours: 12.0
  evaluation_minutes: 20.0
  curve_window_minutes: 20.0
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
