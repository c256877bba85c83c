// The agent's checks name its config's fields ("MpoConfig.batch_size = -5 is invalid: ..."); the
// learner node's parameters carry the fields' names, so a check's message is said as the
// parameter's. ROS-free, unit-tested.
#pragma once

#include <string>

namespace quadruped_mpo_node {

// A field's message as the parameter's: "parameter ~batch_size = -5 is invalid: ...". A message
// that names no config field comes back unchanged.
std::string asParameterMessage(const std::string& message);

}  // namespace quadruped_mpo_node
