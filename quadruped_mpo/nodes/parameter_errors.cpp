#include "parameter_errors.h"

namespace quadruped_mpo_node {

std::string asParameterMessage(const std::string& message) {
  // "MpoConfig.<field> ..." or "AgentConfig.<field> ...": the field is the parameter.
  for (const std::string prefix : {"MpoConfig.", "AgentConfig."}) {
    if (message.rfind(prefix, 0) == 0) return "parameter ~" + message.substr(prefix.size());
  }
  return message;
}

}  // namespace quadruped_mpo_node
