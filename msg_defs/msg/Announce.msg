# Who a node of the run is: the start-up handshake (docs/ros.md, "Start-up").
#
# Every controller publishes one per robot it runs on /swarm/announce, the
# recorder one on /swarm/recorder, the arena one on /swarm/run; all three
# topics are reliable and transient local, depth 1 (a late reader gets each
# writer's newest announcement at once). The arena starts tick 0 only when
# every robot 0..N-1 has exactly one controller announced for its run, and
# each recorder it was told to wait for (arena.recorders) has announced too.

# Version of the protocol between arena, controllers and recorder
# (topics, messages, lockstep rules). An announcement of another version
# is refused with an error naming the node.
uint16 PROTOCOL_VERSION = 1

# Values of `role`.
uint8 ROLE_ARENA = 1
uint8 ROLE_CONTROLLER = 2
uint8 ROLE_RECORDER = 3

# ROLE_ARENA on /swarm/run, ROLE_CONTROLLER on /swarm/announce,
# ROLE_RECORDER on /swarm/recorder; any other role there is refused.
uint8 role

# The protocol version the sender speaks (PROTOCOL_VERSION of its build).
uint16 protocol

# Controller: the robot it runs (one announcement per robot, also when
# one process hosts several). Arena: 0..N-1, every robot of the world.
# Recorder: empty.
uint32[] robot_ids

# Controller: the random non-zero number it stamps on every RobotCommand
# (RobotCommand.sender), drawn when its node starts. 0 is never valid.
# Arena and recorder: a random non-zero number of their own.
uint64 sender

# The run this announcement answers: the arena draws a random non-zero
# run id when it starts and publishes it here; a controller or recorder
# announces again with the run id whenever it hears a new one (0: no
# arena heard yet). A new run id is a new run: a controller then forgets
# its per-run state (see docs/ros.md, "Arena restart").
uint64 run

# The fully qualified name of the node, e.g. "/robot_3/controller".
string node

# The topics this node publishes for the run (fully qualified), e.g.
# ["/robot_3/command", "/robot_3/decision"]: the recorder waits until it
# records each of them before it announces itself, so a bag starts at
# tick 0 with every topic, and a controller that publishes no decision
# records simply does not list them.
string[] publishes

# The sender's resolved settings as JSON ("" when not given): the arena's
# world configuration, a controller's robot configuration. The recorder
# writes their hash (swarm_rl.experiments.provenance.settings_hash, the
# one results rows carry) into the bag's metadata.yaml.
string settings

# True in the last announcement of a node that stops cleanly (a recorder
# that closed its bag): it withdraws itself. A recorder that disappears
# without it has died (docs/ros.md, "Recorder death").
bool leaving
