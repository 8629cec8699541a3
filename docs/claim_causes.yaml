# The measured cause of each claim that does not agree under any reading of
# config/experiments/readings.yaml, written from results/readings,
# results/learning_half_hour, results/learning_12h and bench/oracle_council.py
# (2026-12-16, Intel Xeon, 2 cores). `report --notes docs/claim_causes.yaml`
# prints each beside its claim in docs/reproduction.md. Rewrite it when the
# results change: it is the one hand-written part of that report.
1: >-
  At 4 robots the five methods lie within 5 % of each other (defaults; 3-16 %
  under the other readings, 45 % with the foot-bot body), but 5 seeds cannot show equivalence within 15 %
  (TOST inconclusive). At 12 robots dynamic window is 32 % ahead (425 pucks
  against 315-340, arena 1, defaults) under every reading (spread 31-42 %; 79 %
  with the foot-bot body). In this world robots spend a third of their time in
  collision stages already at 12 robots (C/(C+P) 0.35 modular, 0.38 random,
  0.40 dynamic window), so the avoidance rule matters there, and dynamic
  window's "free sector closest to the heading" keeps its robots on course
  (P per stage 1.49 s against 1.29-1.30 s).
2: >-
  R-learning learns its reward, and its reward does not track deliveries. After
  the paper's 12 h (arena 1, 28 robots, defaults, results/learning_12h) its
  learned tables raise the mean stage reward from -3.47 (fresh tables, same
  world state) to -1.44 and cut C/(C+P) from 0.66 to 0.53, yet deliver 94
  fewer pucks (learned minus fresh -94 [-138, -50]; 848 against 942). In the
  readings sweep R-learning is 212-415 pucks behind dynamic window at 28 robots
  under every reading but the foot-bot body, where all methods jam (R-learning
  9 behind, inconclusive).
3: >-
  Under the default clear vote (sector) a blocked learner holds only m/8 of the
  council's mass (m blocked sensors), so even a perfect learner cannot steer the
  robot: bench/oracle_council.py gives every blocked learner dynamic window's
  own choice and the modular method then delivers 248 pucks at 8 robots and 546
  at 28 (arena 1, 3 seeds, 10 min) against dynamic window's 280 and 834 (random
  239 and 474). Under the heading reading the same bound is 278 and 867 and the
  learned tables deliver 274 and 789, and the claim partly agrees
  (defaults + clear vote = heading: modular -23..+1 % of dynamic window). The
  low end of previous + clear vote = heading (-71 %) is arena 2 at 28 robots,
  where the delta reward's learned tables jam the corner: 49 pucks learned
  against 255 with fresh tables.
5: >-
  Of its three parts, "dynamic window ahead of modular in arena 3" agrees
  (+12..+60 %), "modular ahead of random" is within -2..+5 % (inconclusive with
  5 seeds), and "arena 3 easier than arena 1" holds only where the paper's
  reason applies: with two bases the crowd splits, and at 28 robots arena 3 is
  ahead (ratio 0.99-1.13). At 4 and 12 robots, where robots rarely meet, arena 3
  delivers 6-15 % fewer pucks. bench/forage_times.py (random method, 3 seeds,
  20 min) splits a puck's time: in arena 3 the carry home is shorter (2.8 s
  against 3.7 s at 4 robots, 4.1 against 6.0 s at 12) but the search for the
  next puck is longer (15.9 against 14.1 s, 20.6 against 17.3 s): a robot
  leaves a base near a corner, farther from the pucks on average (0.61 m from
  a base centre to a uniform point, against 0.47 m from arena 1's central base),
  and search time is most of a puck's time. The wall rule is not it: carriers
  are turned back by a wall 0.02-0.05 times per puck.
6: >-
  Modular keeps its performance (omega / delta 0.96-1.07 at the defaults, 8 of
  9 points equivalent), but R-learning does not fall: omega / delta 0.85-1.06 at
  the defaults, and "falls" disagrees under every reading. Learning moves R-learning's deliveries little and rather down
  (learned minus fresh at 28 robots, arena 1: -50 [-81, -18] pucks with delta,
  -5 [-26, +17] with omega), so the reward it learns from cannot make it fall
  sharply; the two rewards also rank a stage alike (delta = P - C - 2(n - 1) C
  for n robots in the collision, omega = P - C).
7: >-
  The algorithmic set holds dynamic window, the best single method here:
  R-learning over Repel, Dynamic Window and Aggression is ahead of vectorial
  R-learning at 6 of 9 points at the defaults (by 2-52 %; the other 3 within
  noise), and the claim disagrees under every reading (vectorial ahead by at
  most 7 % at a point, algorithmic by up to 35-64 %).
  Its fresh tables, an even mixture of the three algorithms, deliver more still:
  learned minus fresh -193 [-228, -158] pucks at 28 robots in arena 1 after
  0.25 h and -513 [-626, -401] after 12 h, while learning raises its stage
  reward (-2.64 fresh, -1.22 learned at 12 h): the same misalignment of reward
  and deliveries as in claim 2.
