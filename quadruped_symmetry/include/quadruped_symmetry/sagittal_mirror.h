// The sagittal mirror (reflection y -> -y of the torso frame) of a robot's observations, actions
// and joints, derived from its URDF and the names of its observation and action entries.
#pragma once

#include <string>
#include <vector>

#include "quadruped_symmetry/joint_mirror.h"
#include "quadruped_symmetry/signed_permutation.h"
#include "quadruped_symmetry/vector_mirror.h"

namespace quadruped_symmetry {

struct SagittalMirrorOptions {
  JointMirrorOptions joints;              // side tokens, geometric tolerances, base link
  double coefficient_tolerance = 1e-9;    // tendon coefficients and control ranges must mirror to this

  // Throws std::invalid_argument naming the bad value.
  void validate() const;
};

struct SagittalMirror {
  SignedPermutation observation;              // mirrored_obs[i] = observation.sign[i] * obs[observation.perm[i]]
  SignedPermutation action;                   // the same for actions (and activations)
  std::vector<std::string> observation_names;
  std::vector<std::string> action_names;      // actuator names in action order
  std::vector<std::string> joint_names;       // observed joints in observation order, then the others
  SignedPermutation joints;                   // on joint values ordered as joint_names

  // The joint pairs (each pair once, a self-mirrored joint with itself) with their signs.
  struct JointPair {
    std::string joint;
    std::string counterpart;
    int sign;
  };
  std::vector<JointPair> jointPairs() const;

  // The joint map for values ordered as `order` (joint_states of any order): each name one of
  // joint_names, once, with its counterpart. Throws std::invalid_argument naming the joint.
  SignedPermutation jointMapFor(const std::vector<std::string>& order) const;
};

// Derives the three maps and validates them: involutions, sizes equal to the entries, every
// entry covered. Throws std::invalid_argument (see deriveJointMirror, mirrorActuators and
// mirrorEntries for what it checks) naming the joint, actuator or entry and the numbers.
SagittalMirror deriveSagittalMirror(const RobotJoints& robot, const std::vector<MirrorEntry>& observation,
                                    const std::vector<ActuatorDrive>& actuators,
                                    const SagittalMirrorOptions& options = {});

// The map as one JSON object: observation_perm, observation_sign, observation_names, action_perm,
// action_sign, action_names, joint_names, joint_perm, joint_sign, joint_pairs.
std::string toJson(const SagittalMirror& mirror);

}  // namespace quadruped_symmetry
