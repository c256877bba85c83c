// The mirror of observation and action vectors, built entry by entry from what each entry is
// (a joint angle, an actuator's activation, a component of a sensor's vector...) and the joint
// mirror: no index is typed in by hand.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "quadruped_symmetry/joint_mirror.h"
#include "quadruped_symmetry/side_names.h"
#include "quadruped_symmetry/signed_permutation.h"

namespace quadruped_symmetry {

// How an entry transforms under the reflection y -> -y.
enum class EntryRule {
  kJointAngle,          // follows its joint: the counterpart's angle, times the joint's sign
  kJointVelocity,       // the same for velocities
  kActuatorActivation,  // follows its actuator (see mirrorActuators)
  kPolarComponent,      // velocity, acceleration, force: component y (1) flips
  kAxialComponent,      // angular velocity, torque: components x and z (0, 2) flip
  kInvariant,           // a scalar that keeps its value (torso upright)
};

const char* toString(EntryRule rule);

struct MirrorEntry {
  std::string name;    // for the errors and the printed map, e.g. "imu/gyro/axial/2"
  std::string source;  // joint, actuator or sensor name; sensors with side tokens swap sides
  EntryRule rule = EntryRule::kInvariant;
  int component = 0;   // 0, 1, 2 for vector components; 0 otherwise
};

// An actuator as a linear drive of joints: one (joint, 1) for a joint actuator, the tendon's
// coefficients for a fixed tendon.
struct ActuatorDrive {
  std::string name;
  std::vector<std::pair<std::string, double>> joints;
  double ctrl_min = -1.0;
  double ctrl_max = 1.0;
};

// The action mirror: actuator a's counterpart b drives the mirror image of a's joints,
// coefficient_b(counterpart(j)) = s * sign(j) * coefficient_a(j) for one s = +-1 for all j, and s
// is the sign; control ranges must agree ([lo, hi] -> [-hi, -lo] when s = -1), and an actuator
// whose name has a side token must pair with the actuator named with the sides swapped. Throws
// std::invalid_argument naming the actuators, joints and coefficients when this fails.
SignedPermutation mirrorActuators(const std::vector<ActuatorDrive>& actuators, const JointMirror& joints,
                                  const SideTokens& tokens, double tolerance = 1e-9);

// The mirror of a vector laid out as `entries`. Joint entries go to the counterpart joint's entry
// of the same rule, activations to the counterpart actuator's (from action_mirror), sensor vectors
// and scalars to the entry of the same rule and component of the sensor named with the sides
// swapped (itself without side tokens). Throws std::invalid_argument naming the entry for an
// unknown joint or actuator, a missing counterpart entry, a repeated entry, a component outside
// 0..2, or a vector that lacks a component.
SignedPermutation mirrorEntries(const std::vector<MirrorEntry>& entries, const JointMirror& joints,
                                const std::vector<ActuatorDrive>& actuators, const SignedPermutation& action_mirror,
                                const SideTokens& tokens);

}  // namespace quadruped_symmetry
