// The agent's checks name its config's fields ("MpoConfig.batch_size = -5 is invalid: ..."); the
// learner node's parameters carry the fields' names, and the launch files set some of them under
// other names (train.launch batch:= sets ~batch_size). ROS-free, unit-tested.
#pragma once

#include <string>

namespace quadruped_mpo_node {

// A field's message as the parameter's: "parameter ~batch_size = -5 is invalid: ... (train.launch,
// learner.launch: batch:=)"; the launch argument named where it differs from the parameter.
// A message that names no config field comes back unchanged.
std::string asParameterMessage(const std::string& message);

}  // namespace quadruped_mpo_node
