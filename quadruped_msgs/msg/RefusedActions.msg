# How many actions the sim refused, and why the last one was refused.
std_msgs/Header header
uint64 count             # all refusals since the node started
string last_reason       # names what was wrong with the last refused action
# The count by kind of problem (they add up to count).
uint64 wrong_size        # not 12 values
uint64 not_finite        # a NaN or infinite entry
uint64 stale             # answers an older step, another episode, or a step already answered
uint64 not_published     # answers a step that has not been published yet
uint64 driven            # a command while Actions drive the sim (a learner): its data would not be what was applied
