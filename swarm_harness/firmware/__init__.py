"""The fixed-point learner against its C build: traces of real runs and the builds replaying them.

- `trace`: records the decisions of an in-process run (world and robots) in
  ``ucb.arithmetic: fixed`` (docs/model.md, "Trace files");
- `build`: builds ``firmware/`` and replays a trace through its host harness
  and its ATmega328P build under simavr.

``python -m swarm_harness.firmware trace --out FILE [...]`` (see ``--help``).
"""
