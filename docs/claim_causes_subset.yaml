# Notes beside the claims of docs/reproduction_subset.md (results/subset, the
# committed subset at the issue-11 defaults). The causes were measured on the
# readings sweep, whose "defaults" reading is these defaults; each note says
# where. `report --notes docs/claim_causes_subset.yaml`.
1: >-
  From the readings sweep at these defaults (docs/reproduction.md, claim 1):
  Dynamic window's "free sector closest to the heading" keeps its robots on
  course once robots meet often (a third of the time in collision stages at 12
  robots), so it pulls ahead of the other four methods from 8 robots on.
2: >-
  From the readings sweep at these defaults (docs/reproduction.md, claim 2): R-learning raises the stage
  reward it learns from while its deliveries fall (after 12 h at 28 robots:
  learned minus fresh tables -94 [-138, -50] pucks); the reward does not track
  deliveries in this world.
3: >-
  From the readings sweep at these defaults (docs/reproduction.md, claim 3): Under the default clear vote
  (sector) a blocked learner holds m/8 of the council's mass; even a perfect
  learner then lifts modular only to 546 pucks against dynamic window's 834 at
  28 robots (bench/oracle_council.py, 10 minutes).
5: >-
  From the readings sweep at these defaults (docs/reproduction.md, claim 5): Arena 3 is ahead only where its
  two bases split a crowd; at low density a robot leaving a corner base searches
  longer (bench/forage_times.py).
6: >-
  From the readings sweep at these defaults (docs/reproduction.md, claim 6): Modular keeps its performance
  with omega; R-learning does not fall, because learning moves its deliveries
  little either way.
7: >-
  From the readings sweep at these defaults (docs/reproduction.md, claim 7): The algorithmic set contains
  dynamic window, the best single method here, and its fresh tables (an even
  mixture of the three algorithms) deliver more than learned ones.
