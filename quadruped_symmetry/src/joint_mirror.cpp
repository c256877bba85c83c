#include "quadruped_symmetry/joint_mirror.h"

#include "number_format.h"

#include <cmath>
#include <map>
#include <stdexcept>

namespace quadruped_symmetry {
namespace {

// The reflection of the base frame about its x-z plane.
const Eigen::Vector3d kReflect(1.0, -1.0, 1.0);

// The subject of an error about a pair, with its verb: "joints 'a' and 'b' have" or, for a
// joint without side token, "joint 'a' (no side token: its own mirror) has".
std::string pairName(const JointGeometry& a, const JointGeometry& b, const char* plural_verb, const char* singular_verb) {
  return a.name == b.name ? "joint '" + a.name + "' (no side token: its own mirror) " + singular_verb
                          : "joints '" + a.name + "' and '" + b.name + "' " + plural_verb;
}

bool near(double a, double b, double tolerance) { return std::abs(a - b) <= tolerance; }

// Sign of a movable joint pair from the axes: the reflected axis of `a` against the axis of `b`.
int axisSign(const JointGeometry& a, const JointGeometry& b, double tolerance) {
  // Hinge axes are axial vectors (det(R) R a = -R a), slide axes polar (R a).
  const bool axial = a.type != JointType::kPrismatic;
  const Eigen::Vector3d reflected = (axial ? -1.0 : 1.0) * kReflect.cwiseProduct(a.axis);
  if ((reflected - b.axis).lpNorm<Eigen::Infinity>() <= tolerance) return 1;
  if ((reflected + b.axis).lpNorm<Eigen::Infinity>() <= tolerance) return -1;
  throw std::invalid_argument(pairName(a, b, "have", "has") + " axes that do not mirror: the reflected axis of '" + a.name + "' " + formatVector(reflected) +
                              (axial ? " (axial: -R a)" : " (polar: R a)") + " is neither equal nor opposite to the axis of '" +
                              b.name + "' " + formatVector(b.axis) + " in the base frame (tolerance " +
                              formatNumber(tolerance) + "): the robot is not mirror-symmetric");
}

// The counterpart's limits are the joint's, swapped and negated when the sign is -1.
void checkLimits(const JointGeometry& a, const JointGeometry& b, int sign, double tolerance) {
  if (a.has_position_limits) {
    const double lo = sign > 0 ? a.lower : -a.upper;
    const double hi = sign > 0 ? a.upper : -a.lower;
    if (!near(lo, b.lower, tolerance) || !near(hi, b.upper, tolerance)) {
      throw std::invalid_argument(pairName(a, b, "have", "has") + " asymmetric limits: '" + a.name + "' " +
                                  formatRange(a.lower, a.upper) + " mirrors (sign " + std::to_string(sign) + ") to " +
                                  formatRange(lo, hi) + " but '" + b.name + "' has " + formatRange(b.lower, b.upper));
    }
  }
  if (!near(a.effort, b.effort, tolerance) || !near(a.velocity, b.velocity, tolerance)) {
    throw std::invalid_argument(pairName(a, b, "have", "has") + " asymmetric effort/velocity limits: " +
                                formatRange(a.effort, a.velocity) + " and " + formatRange(b.effort, b.velocity));
  }
}

}  // namespace

void JointMirrorOptions::validate() const {
  tokens.validate();
  for (const auto& [name, value] : {std::pair<const char*, double>{"position_tolerance", position_tolerance},
                                    {"axis_tolerance", axis_tolerance},
                                    {"limit_tolerance", limit_tolerance}}) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string("joint mirror options: ") + name + " = " + formatNumber(value) +
                                  " must be finite and >= 0");
    }
  }
}

int JointMirror::index(const std::string& name) const {
  for (int i = 0; i < size(); ++i) {
    if (names[i] == name) return i;
  }
  return -1;
}

SignedPermutation JointMirror::permutationFor(const std::vector<std::string>& order) const {
  std::map<std::string, int> position;
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (index(order[i]) < 0) throw std::invalid_argument("joint '" + order[i] + "' is not a movable joint of the URDF");
    if (!position.emplace(order[i], static_cast<int>(i)).second) {
      throw std::invalid_argument("joint '" + order[i] + "' is listed twice");
    }
  }
  std::vector<int> perm(order.size());
  std::vector<int> signs(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int j = index(order[i]);
    const auto it = position.find(names[counterpart[j]]);
    if (it == position.end()) {
      throw std::invalid_argument("joint '" + order[i] + "' is listed without its counterpart '" +
                                  names[counterpart[j]] + "'");
    }
    perm[i] = it->second;
    signs[i] = sign[j];
  }
  return SignedPermutation(std::move(perm), std::move(signs));
}

JointMirror deriveJointMirror(const RobotJoints& robot, const JointMirrorOptions& options) {
  options.validate();
  const std::vector<JointGeometry>& joints = robot.joints;
  std::vector<std::string> all_names;
  for (const JointGeometry& g : joints) all_names.push_back(g.name);
  // Counterparts by name over every joint (fixed ones place links, so they must mirror too).
  const std::vector<int> counterpart = pairBySide(all_names, options.tokens, robot.source + ": joint");

  // Non-finite geometry (a URDF with "nan" in it) would pass every tolerance test below, since
  // comparisons with NaN are false: refuse it by name first.
  for (const JointGeometry& g : joints) {
    const bool finite = g.origin.allFinite() && g.axis.allFinite() && std::isfinite(g.lower) && std::isfinite(g.upper) &&
                        std::isfinite(g.effort) && std::isfinite(g.velocity);
    if (!finite) {
      throw std::invalid_argument(robot.source + ": joint '" + g.name + "' has a non-finite origin, axis or limit (origin " +
                                  formatVector(g.origin) + ", axis " + formatVector(g.axis) + ", limits " +
                                  formatRange(g.lower, g.upper) + ")");
    }
  }

  // Geometry of every pair; signs of the movable ones.
  std::vector<int> sign(joints.size(), 1);
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const JointGeometry& a = joints[i];
    const JointGeometry& b = joints[counterpart[i]];
    if (a.type != b.type) {
      throw std::invalid_argument(robot.source + ": " + pairName(a, b, "have", "has") + " different types (" + toString(a.type) +
                                  " and " + toString(b.type) + ")");
    }
    const Eigen::Vector3d mirrored_origin = kReflect.cwiseProduct(a.origin);
    if ((mirrored_origin - b.origin).lpNorm<Eigen::Infinity>() > options.position_tolerance) {
      throw std::invalid_argument(robot.source + ": " + pairName(a, b, "have", "has") + " asymmetric origins in the base frame '" +
                                  robot.base_link + "': '" + a.name + "' at " + formatVector(a.origin) + " mirrors to " +
                                  formatVector(mirrored_origin) + " but '" + b.name + "' is at " + formatVector(b.origin) +
                                  " (tolerance " + formatNumber(options.position_tolerance) + " m)");
    }
    const int parent_a = a.parent_joint < 0 ? -1 : counterpart[a.parent_joint];
    if (parent_a != b.parent_joint) {
      const auto label = [&](int j) { return j < 0 ? std::string("the base") : "joint '" + joints[j].name + "'"; };
      throw std::invalid_argument(robot.source + ": " + pairName(a, b, "hang", "hangs") + " from non-mirrored parents: '" + a.name +
                                  "' below " + label(a.parent_joint) + " (whose counterpart is " + label(parent_a) +
                                  ") but '" + b.name + "' below " + label(b.parent_joint));
    }
    if (a.type == JointType::kFixed) continue;
    try {
      sign[i] = axisSign(a, b, options.axis_tolerance);
      checkLimits(a, b, sign[i], options.limit_tolerance);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(robot.source + ": " + e.what());
    }
  }

  // The map over the movable joints, in the URDF's order.
  JointMirror mirror;
  std::vector<int> movable_index(joints.size(), -1);
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].type == JointType::kFixed) continue;
    movable_index[i] = mirror.size();
    mirror.names.push_back(joints[i].name);
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (movable_index[i] < 0) continue;
    mirror.counterpart.push_back(movable_index[counterpart[i]]);
    mirror.sign.push_back(sign[i]);
  }
  // A reflection applied twice is the identity.
  const SignedPermutation check(mirror.counterpart, mirror.sign);
  if (!check.isInvolution()) {
    throw std::logic_error(robot.source + ": the derived joint mirror is not an involution");
  }
  return mirror;
}

JointMirror deriveJointMirrorFromFile(const std::string& path, const JointMirrorOptions& options) {
  return deriveJointMirror(loadUrdfFile(path, options.base_link), options);
}

}  // namespace quadruped_symmetry
