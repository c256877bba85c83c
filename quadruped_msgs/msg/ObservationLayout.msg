# What each value of EnvStep.observation is, so that a step can be read: observation[i] is names[i].
# The sim node sends it once, latched, on observation_layout.
string[] names         # one per value, block/source/kind/component, e.g. egocentric_state/yaw_front_left/angle/0
                       # (the mirror map's observation_names)
string[] blocks        # the blocks in order: egocentric_state, torso_velocity, torso_upright, imu, force_torque
uint32[] block_begin   # index of each block's first value
uint32[] block_end     # one past each block's last value
