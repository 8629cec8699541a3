"""The harnesses: what runs the world and the robots side by side (no rclpy here).

Neither core imports this package; it imports both (docs/architecture.md, "Layers"):

- `experiments`: sweeps over methods, rewards, arenas and seeds, their results
  stores, figures and the reproduction report (``python -m swarm_harness.experiments``);
- `envs`: the PettingZoo and Gymnasium environments over the world;
- `bag`: reading, summarising, plotting, rendering and recovering recorded runs
  (``python -m swarm_harness.bag``);
- `firmware`: decision traces of in-process runs in fixed-point mode and the C
  learner's host and AVR builds that replay them (``python -m swarm_harness.firmware``).
"""
