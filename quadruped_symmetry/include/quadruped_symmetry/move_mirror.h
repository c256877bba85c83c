// The sagittal mirror of quadruped_sim's Move environment in one call, and the mirror of its
// MuJoCo physics state (for rollouts of the mirrored twin). Links quadruped_move_env.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "quadruped_sim/move_env.h"
#include "quadruped_sim/observation_layout.h"
#include "quadruped_symmetry/sagittal_mirror.h"

namespace quadruped_symmetry {

// The environment's layout and actuators in the mirror's terms; observation names are
// "block/source/kind/component" (e.g. "imu/gyro/axial_vector/2").
std::vector<MirrorEntry> toMirrorEntries(const quadruped_sim::ObservationLayout& layout);
std::vector<ActuatorDrive> toActuatorDrives(const std::vector<quadruped_sim::ActuatorInfo>& actuators);

// The mirror of `env`'s observations and actions, derived from the URDF file (empty: the URDF
// shipped with quadruped_sim, defaultUrdfPath()) and the environment's layout and actuators.
SagittalMirror deriveMoveMirror(const quadruped_sim::MoveEnv& env, const std::string& urdf_path = "",
                                const SagittalMirrorOptions& options = {});

// The same from URDF text (the robot_description parameter); `source` labels the errors.
SagittalMirror deriveMoveMirrorFromUrdfString(const quadruped_sim::MoveEnv& env, const std::string& urdf_xml,
                                              const std::string& source = "robot_description",
                                              const SagittalMirrorOptions& options = {});

// Without an environment at hand: loads the MJCF (empty: defaultModelPath()) to read the layout.
SagittalMirror deriveMoveMirror(const std::string& urdf_path = "", const std::string& model_path = "",
                                const SagittalMirrorOptions& options = {});

// The reflection of a MuJoCo state of the Move model: free joint position y -> -y, orientation
// (w, x, y, z) -> (w, -x, y, -z) (R Q R), linear velocity (world) y -> -y, angular velocity
// (body frame) x, z -> -x, -z; hinges by the joint mirror, activations by the action mirror;
// qacc_warmstart like qvel. All three are signed permutations.
class PhysicsStateMirror {
 public:
  // Throws std::invalid_argument naming a model joint or actuator the mirror does not know, a
  // joint type other than free/hinge/slide, or a hinge whose qpos0 is not 0.
  PhysicsStateMirror(const mjModel* model, const SagittalMirror& mirror);

  quadruped_sim::PhysicsState apply(const quadruped_sim::PhysicsState& state) const;

  const SignedPermutation& qpos() const { return qpos_; }
  const SignedPermutation& qvel() const { return qvel_; }
  const SignedPermutation& act() const { return act_; }

 private:
  SignedPermutation qpos_;
  SignedPermutation qvel_;
  SignedPermutation act_;
};

}  // namespace quadruped_symmetry
