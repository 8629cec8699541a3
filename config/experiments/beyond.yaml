# Beyond the paper (issue 23): three readings chosen from the decomposition of
# what learning adds (docs/model.md, "Beyond the paper"), each measured with
# its three arms (learned tables, fresh tables, the oracle bound) from
# identical copies of the world at the end of learning. Arena 1, 12 and 28
# robots, 10 seeds; the modular method (the readings are about its learners
# and council) and dynamic window (once, for claim 3's test). Run twice,
# 0.5 h and 2 h of learning:
#   python -m swarm_harness.experiments run config/experiments/beyond.yaml \
#       --out results/beyond/half_hour --protocol.learning_hours 0.5 --workers 2
#   python -m swarm_harness.experiments run config/experiments/beyond.yaml \
#       --out results/beyond/two_hours --workers 2
# (results/beyond/two_hours was run in two steps, 5 seeds at 28 robots first,
# then the rest: its rows carry two code versions, with the same robot code.)
# The beyond readings run on the hybrid path (the one-pass kernel does not
# implement them); 0.5 h took 32 minutes of 2 busy cores, 2 h about 30.
name: beyond
description: >-
  Readings beyond the paper, learned vs fresh tables vs the oracle bound
  (arena 1; 12 and 28 robots; 10 seeds; the modular method; dynamic window
  for claim 3).
sweep:
  arenas: [arena1]
  robots: [12, 28]
  seeds: {first: 0, count: 10}
protocol:
  learning_hours: 2.0
  evaluation_minutes: 20.0
  curve_window_minutes: 10.0
execution:
  rows_per_batch: 360
comparisons:
  - name: modular
    title: The modular method, learned vs fresh vs oracle
    methods: [modular, dynamic_window]
readings:
  - name: default
    label: defaults (the paper's reading)
    description: The repository's defaults, the reference of the readings below.
  - name: progress_reward
    label: progress reward (beyond the paper)
    description: >-
      A task-aligned stage reward: the displacement over the stage along the
      foraging course held when the stage began (toward the base when
      carrying, the search heading otherwise), per second of the stage. The
      paper's rewards score collision time, which does not rank methods by
      deliveries (issue 23).
    robot: {reward.kind: progress}
    applies_to: [modular]
  - name: confidence_council
    label: confidence-weighted council (beyond the paper)
    description: >-
      Blocked learners weighted by how sure they are: (8 / m) n / (n + 20)
      each, n the stages the learner has seen in its state, instead of one
      vote each (m/8 of the mass), so that learned votes can steer and fresh
      ones cannot.
    robot: {council.blocked_weight: confidence}
    applies_to: [modular]
  - name: wall_state
    label: robot / wall state (beyond the paper)
    description: >-
      Per-sensor state clear / robot / wall (3 states); the learners of robot
      and wall sensors are asked, so a sensor facing a wall no longer votes
      its own direction (into the wall) by rule.
    robot: {method.state: kind}
    applies_to: [modular]
