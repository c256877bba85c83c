#include "parameter_errors.h"

#include <cctype>
#include <map>

namespace quadruped_mpo_node {

std::string asParameterMessage(const std::string& message) {
  // The launch files' arguments that set a learner parameter of another name.
  static const std::map<std::string, std::string> launch_arguments{
      {"batch_size", "batch"},
      {"policy_learning_rate", "learning_rate"},
      {"critic_learning_rate", "learning_rate"},
      {"divide_epsilon_mean_by_action_dim", "divide_epsilon_mean"},
  };
  for (const std::string prefix : {"MpoConfig.", "AgentConfig."}) {
    if (message.rfind(prefix, 0) != 0) continue;
    std::size_t end = prefix.size();
    while (end < message.size() && (std::isalnum(static_cast<unsigned char>(message[end])) || message[end] == '_')) ++end;
    const std::string field = message.substr(prefix.size(), end - prefix.size());
    std::string rewritten = "parameter ~" + message.substr(prefix.size());
    const auto argument = launch_arguments.find(field);
    if (argument != launch_arguments.end()) {
      rewritten += " (train.launch, learner.launch: " + argument->second + ":=)";
    }
    return rewritten;
  }
  return message;
}

}  // namespace quadruped_mpo_node
