# The sagittal mirror as signed permutations: out[i] = sign[i] * in[perm[i]].
std_msgs/Header header
string[] observation_names   # one name per observation entry (block/source/kind/component)
int32[] observation_perm
int8[] observation_sign
string[] action_names        # actuator names in action order
int32[] action_perm
int8[] action_sign
string[] joint_names         # hinge joints in observation order
int32[] joint_perm           # counterpart of each joint
int8[] joint_sign            # sign of each joint's mirror
