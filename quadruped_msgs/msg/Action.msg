# An action for the sim, answering one EnvStep.
std_msgs/Header header
uint64 episode_id        # the EnvStep's episode_id this action answers
uint32 step_index        # the EnvStep's step_index this action answers
float64[] action         # 12 values in the Move actuator order; clipped to the control ranges
