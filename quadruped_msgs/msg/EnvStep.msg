# One environment step, bundled so that a learner receives it atomically.
# header.stamp is the simulation time (it never jumps backwards across episodes).
std_msgs/Header header
uint64 session           # random, drawn when the sim node starts: a new value means the sim restarted
uint64 episode_id        # counts episodes of this sim node since it started
uint32 step_index        # 0 for the first step after a reset, then 1..episode_steps
float32[] observation    # 78 values in the Move layout order
float64 reward           # reward for reaching this step (0 on the first step)
float64 discount         # 1 within an episode (the Move task has no terminations)
bool first               # returned by a reset
bool last                # the episode is over
bool truncated           # last because of the time limit: bootstrap through it
string end_reason        # "", "time_limit" or "diverged: <message>"
uint64 seed              # the seed of this episode's reset (to replay it in-process)
# What the sim applied to reach this step, so that a learner stores only its own actions:
uint8 APPLIED_NONE = 0     # nothing: a first step, or a paced sim's zeros before any action of the episode
uint8 APPLIED_ACTION = 1   # a quadruped_msgs/Action; applied_step_index is the step of this episode it answered
uint8 APPLIED_COMMAND = 2  # a command (std_msgs/Float64MultiArray, by hand)
uint8 APPLIED_STEP = 3     # a call of the step service
uint8 applied_by
uint32 applied_step_index  # APPLIED_ACTION: the step_index its Action answered (0 otherwise)
float64[] applied_action   # the 12 values applied, as received (the environment clips them); empty on a first step
