"""The fixed-point modular learner (``ucb.arithmetic: fixed``, issue 16): integer arithmetic only.

Modules (no rclpy; floats only where the tables are computed, on the host):

- `arith`: Q16.16 formats, the LN / INV_SQRT tables, ln_q, inv_sqrt_q, isqrt, sqrt_q, tdiv;
- `pcg32`: each robot's PCG32 generator, vectorised;
- `learner`: the batched fixed CT-UCB1 learners and the integer council;
- `modular`: the modular method's fixed mode (quantised settings, decide, learn);
- `kernels`: the same rules compiled (numba), one robot at a time, in the robot core's
  tick (`fixed_tick`, run by `swarm_rl.compiled.FixedPassCore`);
- `reference`: the same rules for one robot in plain Python ints (replays a trace);
- `header`: the C header ``firmware/swarm_tables.h``.

Decision traces of real runs, the equivalence tests' input, are a harness's
(`swarm_harness.firmware`). ``python -m swarm_rl.fixedpoint header`` (see ``--help``). The rules:
docs/model.md, section "The fixed-point modular learner".
"""
