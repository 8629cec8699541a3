# One collision stage's decision by one robot's collision-avoidance
# method, published on /robot_<i>/decision when the stage begins (paper
# Section 3: stage k begins when the method is called and action a_k is
# chosen). The reward of the previous stage (k-1) is computed at that same
# moment and travels in this record.

# Values of `action_space`.
uint8 ACTIONS_VECTORIAL = 0
uint8 ACTIONS_ALGORITHMIC = 1

# stamp: simulated time at which stage k began, seconds.
std_msgs/Header header

# Control tick at which stage k began.
uint64 tick

# The robot's index in the world, 0..N-1.
uint32 robot_id

# k: this robot's stage counter, from 0.
uint32 stage

# The collision-avoidance method, e.g. "modular", "r_learning".
string method

# ACTIONS_VECTORIAL (8 headings) or ACTIONS_ALGORITHMIC
# (0 = Repel, 1 = Dynamic Window, 2 = Aggression).
uint8 action_space

# Per sensor learner, the state it saw: binary states 0 = clear,
# 1 = robot within the collision radius; extended states 0 = clear,
# 1..8 = the sensed robot's relative heading, in 45-degree steps.
uint8[8] sensor_state

# The full state index for methods over the combined state
# (R-learning, CT Q-learning: 0..255, bit i = sensor i blocked); equals
# the packed sensor_state for the modular method too.
uint32 full_state

# Per sensor learner, the action it voted for (heading index 0..7, i*45
# deg counter-clockwise from the robot's heading). Empty for methods
# without per-sensor learners.
uint8[] votes

# The council's fused distribution over the actions (sums to 1); for other
# methods their own choice distribution (epsilon-greedy, uniform, ...).
float32[] distribution

# The chosen action a_k (heading index for vectorial actions, the
# algorithm's index for algorithmic ones).
uint8 action

# Number of robots in the collision n at the start of stage k: this robot
# and the neighbours it senses within the collision radius.
uint8 robots_in_collision

# True when learning is on (the learner tables were updated with the
# previous stage's reward).
bool learning

# The previous stage (k-1), now complete. previous_valid is false for
# stage 0. collision_time C_{k-1} and productive_time P_{k-1} in seconds;
# reward is the value handed to the learner(s) for (s_{k-1}, a_{k-1}),
# in the units of the configured reward ("delta": seconds, "omega":
# seconds, "ei": dimensionless cost).
bool previous_valid
float64 previous_collision_time
float64 previous_productive_time
float64 previous_reward
