# Every world event of one tick, published on /world/events once per tick
# (also when empty, so a listener can tell a quiet tick from a lost one).

# stamp: simulated time at the end of the tick, seconds.
std_msgs/Header header

# The tick these events belong to.
uint64 tick

# Total pucks delivered since the start of the run, all robots.
uint64 delivered_total

# The events, in the order they happened within the tick (robots in index order).
WorldEvent[] events
