#include "mirror_from_message.h"

#include <stdexcept>
#include <vector>

namespace quadruped_mpo_node {

namespace {

// One signed permutation of the message, of the size the learner expects.
quadruped_symmetry::SignedPermutation permutation(const std::vector<int>& perm, const std::vector<int8_t>& sign,
                                                  int expected, const std::string& what, const std::string& dim_param,
                                                  const std::string& source) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument("mirror map from " + source + ": " + why);
  };
  if (static_cast<int>(perm.size()) != expected) {
    fail(what + "_perm has " + std::to_string(perm.size()) + " entries, but the learner's " + what + " has " +
         std::to_string(expected) + " (~" + dim_param + "): the map does not fit this learner's layout");
  }
  if (sign.size() != perm.size()) {
    fail(what + "_sign has " + std::to_string(sign.size()) + " entries, " + what + "_perm " +
         std::to_string(perm.size()));
  }
  quadruped_symmetry::SignedPermutation result;
  try {
    result = quadruped_symmetry::SignedPermutation(perm, std::vector<int>(sign.begin(), sign.end()));
  } catch (const std::invalid_argument& e) {
    fail(what + ": " + e.what());
  }
  if (!result.isInvolution()) fail(what + " map is not its own inverse (mirroring twice must give back the input)");
  return result;
}

}  // namespace

quadruped_mpo::MpoMirror mirrorFromMessage(const quadruped_msgs::MirrorMap& msg, int observation_dim, int action_dim,
                                           const std::string& source) {
  quadruped_mpo::MpoMirror mirror;
  mirror.observation = permutation(msg.observation_perm, msg.observation_sign, observation_dim, "observation",
                                   "observation_dim", source);
  mirror.action = permutation(msg.action_perm, msg.action_sign, action_dim, "action", "action_dim", source);
  return mirror;
}

}  // namespace quadruped_mpo_node
