// The symmetry node's quadruped_msgs/MirrorMap as the learner's mirror (two signed permutations),
// checked against the learner's observation and action sizes before anything uses it.
#pragma once

#include <quadruped_msgs/MirrorMap.h>

#include <string>

#include "quadruped_mpo/core/mirror_augmentation.h"

namespace quadruped_mpo_node {

// Throws std::invalid_argument naming source (e.g. the topic), the field and both sizes when the
// map does not fit observation_dim / action_dim, when a perm/sign pair differs in length, when a
// permutation or a sign is invalid, or when the map is not its own inverse (a mirror is).
quadruped_mpo::MpoMirror mirrorFromMessage(const quadruped_msgs::MirrorMap& msg, int observation_dim, int action_dim,
                                           const std::string& source);

}  // namespace quadruped_mpo_node
