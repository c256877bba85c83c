// The sagittal mirror of a robot's joints, derived from its URDF: counterparts by side tokens,
// signs from the joint axes in the base frame, every pair checked for mirror-image geometry.
#pragma once

#include <string>
#include <vector>

#include "quadruped_symmetry/side_names.h"
#include "quadruped_symmetry/signed_permutation.h"
#include "quadruped_symmetry/urdf_joints.h"

namespace quadruped_symmetry {

struct JointMirrorOptions {
  SideTokens tokens;
  double position_tolerance = 1e-9;  // m: counterpart origins are mirror images to this
  double axis_tolerance = 1e-9;      // on unit axes: reflected axis equal or opposite to this
  double limit_tolerance = 1e-9;     // rad (m for prismatic joints), also used for effort and velocity
  std::string base_link;             // the frame the mirror reflects (y -> -y); empty: the URDF's root

  // Throws std::invalid_argument naming the bad value.
  void validate() const;
};

// The reflection y -> -y of the base frame, acting on joint coordinates: the mirrored
// configuration has q'[i] = sign[i] * q[counterpart[i]].
struct JointMirror {
  std::vector<std::string> names;  // movable joints (revolute, continuous, prismatic), URDF depth-first order
  std::vector<int> counterpart;    // index into names
  std::vector<int> sign;           // +1 or -1

  int size() const { return static_cast<int>(names.size()); }
  // Index of a joint, -1 when it is not a movable joint of the URDF.
  int index(const std::string& name) const;
  // The map for vectors of joint values ordered as `order` (names of this mirror, each once, and
  // closed under the mirror): what joint_states of any order needs. Throws std::invalid_argument
  // naming an unknown joint or a counterpart that `order` lacks.
  SignedPermutation permutationFor(const std::vector<std::string>& order) const;
};

// Derives and checks the mirror. Every joint (fixed ones too) pairs with the joint named with its
// sides swapped, or is its own counterpart when its name has no side token. Each pair must have:
// the same type; mirror-image origins (y -> -y) in the base frame; counterpart parents (the same
// tree shape); axes that map onto each other under the reflection (axial vector a' = -R a for
// hinges, polar a' = R a for prismatic joints): equal gives sign +1, opposite -1; and limits that
// agree ([lo, hi] -> [-hi, -lo] when the sign is -1). Throws std::invalid_argument naming both
// joints and the numbers when any of this fails.
JointMirror deriveJointMirror(const RobotJoints& robot, const JointMirrorOptions& options = {});

// Loads a URDF file (options.base_link) and derives its mirror.
JointMirror deriveJointMirrorFromFile(const std::string& path, const JointMirrorOptions& options = {});

}  // namespace quadruped_symmetry
