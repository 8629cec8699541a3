# The measured cause of each claim that does not agree under any reading of
# config/experiments/readings.yaml, written from results/readings,
# results/learning_half_hour, results/learning_12h (2026-12-16, Intel Xeon, 2
# cores) and results/beyond (issue 23, 2026-12-22). A gain is called learned
# only where learned tables beat fresh ones from the same world state by the
# one-sided Wilcoxon signed-rank test (seeds paired, alpha 0.05; the report's
# "Structure, learning and the bound" tables); 3 seeds are too few for it. `report --notes docs/claim_causes.yaml`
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
  R-learning learns its reward, and its reward does not track deliveries.
  Learned against fresh tables from the same world state (readings sweep,
  defaults, 0.25 h, 5 seeds): fresh > learned at 28 robots in arena 1 (-50
  [-81, -18] pucks, all five seeds down: Wilcoxon p = 0.031) and arena 2 (-30
  [-41, -20]); learned > fresh only at 12 robots in arenas 1 and 3 (+24 [+6,
  +42], +33 [-5, +72]; p = 0.031). After the paper's 12 h (results/learning_12h,
  3 seeds, too few for the test) the learned tables raise the mean stage reward
  from -3.47 to -1.44 and deliver 94 fewer pucks (-94 [-138, -50], paired t).
  Within R-learning's runs at arena 1 / 28 robots stage reward and pucks rank
  oppositely (Spearman rho = -0.92 over its learned and fresh arms, p < 0.001),
  and across the six methods the reward does not rank deliveries (rho = -0.03,
  p = 1.00; dynamic window delivers most with one of the lowest rewards). In
  the readings sweep R-learning is 212-415 pucks behind dynamic window at 28
  robots under every reading but the foot-bot body, where all methods jam
  (R-learning 9 behind, inconclusive).
3: >-
  Where the claim partly agrees, the council's structure does it, not
  learning. Under `council.clear_vote: heading` modular comes within 3-9 % of
  dynamic window in arena 1 (defaults + clear vote = heading: 389 and 790
  pucks at 12 and 28 robots against 425 and 819), but fresh tables from the
  same world state deliver as much (397 and 784): learned minus fresh -8.4
  [-14.6, -2.2] (fresh > learned by the Wilcoxon test) and +6.4 [-30.1, +42.9]
  (p = 0.31), and with the delta reward learned beats fresh at no point of
  arenas 1-3 under that reading. Under the default vote (sector) a blocked
  learner holds m/8 of the council's mass, so even a perfect one moves the
  robot little: the oracle arm (every blocked learner votes dynamic window's
  choice; results/beyond, arena 1, 0.5 h, 10 seeds, 20 min) delivers 687 and
  1079 pucks at 12 and 28 robots against 664 and 952 with fresh and 662 and
  939 with learned tables (learning's share -9 % [-155, +50] and -10 % [-21,
  -1]), and dynamic window 840 and 1652; after 2 h the same picture (oracle
  692 and 1067, learned 674 and 947, fresh 659 and 943). Beyond the paper, a
  task-aligned progress reward makes learning count (learned beats fresh at
  28 robots, +55 [+42, +68] after 0.5 h, p < 0.001, 42 % of the gap to the
  oracle; +20 [+4, +36] after 2 h, p = 0.004) and a confidence-weighted council
  raises the bound to 759 and 1356 (its learners do not reach it), yet no
  reading brings modular within 15 % of dynamic window at these points
  (-20..-45 %; the report's "Beyond the paper"). The low end of previous + clear vote = heading
  (-71 %) is arena 2 at 28 robots, where the delta reward's learned tables jam
  the corner: 49 pucks learned against 255 fresh (-206 [-222, -190], fresh >
  learned).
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
  the defaults, and "falls" disagrees under every reading. Learning does not
  raise R-learning's deliveries at 28 robots with either reward (arena 1,
  defaults: learned minus fresh -50 [-81, -18] pucks with delta, fresh >
  learned by the Wilcoxon test; -5 [-26, +17] with omega, p = 0.78), so the
  reward it learns from cannot make it fall sharply: what both deliver is the
  structure's (fresh tables 477 and 457). The two rewards also rank a stage
  alike (delta = P - C - 2(n - 1) C for n robots in the collision, omega = P -
  C).
7: >-
  The algorithmic set holds dynamic window, the best single method here:
  R-learning over Repel, Dynamic Window and Aggression is ahead of vectorial
  R-learning at 6 of 9 points at the defaults (by 2-52 %; the other 3 within
  noise), and the claim disagrees under every reading (vectorial ahead by at
  most 7 % at a point, algorithmic by up to 35-64 %). That advantage is the
  action set's, not learning's: its fresh tables, an even mixture of the three
  algorithms, deliver more than its learned ones (learned minus fresh -193
  [-228, -158] pucks at 28 robots in arena 1 after 0.25 h, fresh > learned by
  the Wilcoxon test; -442 [-471, -413] after 0.5 h; -513 [-626, -401] after
  12 h, 3 seeds), while learning raises its stage reward (-2.64 fresh, -1.22
  learned at 12 h): within its runs at arena 1 / 28 robots reward and pucks
  rank oppositely (Spearman rho = -0.90, p < 0.001), the misalignment of claim
  2. Its oracle (always Dynamic Window; results/learning_half_hour_arms, 0.5 h,
  28 robots) delivers 1663 pucks against 1751 for the fresh mixture, so the
  even mixture beats the best single algorithm there.
