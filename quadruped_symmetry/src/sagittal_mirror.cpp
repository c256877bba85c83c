#include "quadruped_symmetry/sagittal_mirror.h"

#include "number_format.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadruped_symmetry {
namespace {

// The joint order of the result: as first observed (angle entries), then the unobserved ones.
std::vector<std::string> jointOrder(const JointMirror& joints, const std::vector<MirrorEntry>& observation) {
  std::vector<std::string> order;
  const auto add = [&](const std::string& name) {
    if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
  };
  for (const MirrorEntry& e : observation) {
    if (e.rule == EntryRule::kJointAngle && joints.index(e.source) >= 0) add(e.source);
  }
  for (const std::string& name : joints.names) add(name);
  return order;
}

void checkSize(const SignedPermutation& map, std::size_t expected, const std::string& what) {
  if (map.size() != static_cast<int>(expected) || !map.isInvolution()) {
    throw std::logic_error("the " + what + " mirror has size " + std::to_string(map.size()) + " for " +
                           std::to_string(expected) + " entries or is not an involution");
  }
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

template <typename T, typename F>
std::string array(const std::vector<T>& values, F format) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + format(values[i]);
  return out + "]";
}

std::string ints(const std::vector<int>& v) {
  return array(v, [](int x) { return std::to_string(x); });
}
std::string strings(const std::vector<std::string>& v) { return array(v, quoted); }

}  // namespace

void SagittalMirrorOptions::validate() const {
  joints.validate();
  if (!(coefficient_tolerance >= 0.0) || !std::isfinite(coefficient_tolerance)) {
    throw std::invalid_argument("sagittal mirror options: coefficient_tolerance = " +
                                formatNumber(coefficient_tolerance) + " must be finite and >= 0");
  }
}

std::vector<SagittalMirror::JointPair> SagittalMirror::jointPairs() const {
  std::vector<JointPair> pairs;
  for (int i = 0; i < joints.size(); ++i) {
    const int c = joints.perm()[i];
    if (c >= i) pairs.push_back({joint_names[i], joint_names[c], joints.sign()[i]});
  }
  return pairs;
}

SignedPermutation SagittalMirror::jointMapFor(const std::vector<std::string>& order) const {
  const JointMirror mirror{joint_names, joints.perm(), joints.sign()};
  return mirror.permutationFor(order);
}

SagittalMirror deriveSagittalMirror(const RobotJoints& robot, const std::vector<MirrorEntry>& observation,
                                    const std::vector<ActuatorDrive>& actuators, const SagittalMirrorOptions& options) {
  options.validate();
  // Joints from the URDF's geometry, then actions from the joints, then observations from both.
  const JointMirror joints = deriveJointMirror(robot, options.joints);
  SagittalMirror mirror;
  mirror.action = mirrorActuators(actuators, joints, options.joints.tokens, options.coefficient_tolerance);
  mirror.observation = mirrorEntries(observation, joints, actuators, mirror.action, options.joints.tokens);
  mirror.joint_names = jointOrder(joints, observation);
  mirror.joints = joints.permutationFor(mirror.joint_names);
  for (const MirrorEntry& e : observation) mirror.observation_names.push_back(e.name);
  for (const ActuatorDrive& a : actuators) mirror.action_names.push_back(a.name);
  // Involutions of the right sizes: each entry is covered once.
  checkSize(mirror.observation, observation.size(), "observation");
  checkSize(mirror.action, actuators.size(), "action");
  checkSize(mirror.joints, mirror.joint_names.size(), "joint");
  return mirror;
}

std::string toJson(const SagittalMirror& mirror) {
  std::ostringstream s;
  s << "{\n";
  s << "  \"observation_names\": " << strings(mirror.observation_names) << ",\n";
  s << "  \"observation_perm\": " << ints(mirror.observation.perm()) << ",\n";
  s << "  \"observation_sign\": " << ints(mirror.observation.sign()) << ",\n";
  s << "  \"action_names\": " << strings(mirror.action_names) << ",\n";
  s << "  \"action_perm\": " << ints(mirror.action.perm()) << ",\n";
  s << "  \"action_sign\": " << ints(mirror.action.sign()) << ",\n";
  s << "  \"joint_names\": " << strings(mirror.joint_names) << ",\n";
  s << "  \"joint_perm\": " << ints(mirror.joints.perm()) << ",\n";
  s << "  \"joint_sign\": " << ints(mirror.joints.sign()) << ",\n";
  s << "  \"joint_pairs\": "
    << array(mirror.jointPairs(),
             [](const SagittalMirror::JointPair& p) {
               return "{\"joint\": " + quoted(p.joint) + ", \"counterpart\": " + quoted(p.counterpart) +
                      ", \"sign\": " + std::to_string(p.sign) + "}";
             })
    << "\n}\n";
  return s.str();
}

}  // namespace quadruped_symmetry
