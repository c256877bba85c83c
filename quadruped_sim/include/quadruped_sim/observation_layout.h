// Names every entry of the Move observation, so that the mirror is built from names
// (joint, actuator, sensor) and kinds instead of from hand-typed indices.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace quadruped_sim {

// How an observation entry transforms under a reflection.
enum class EntryKind {
  kAngle,        // hinge angle: follows its joint's mirror sign
  kVelocity,     // hinge velocity: follows its joint's mirror sign
  kActivation,   // actuator activation: follows its actuator's mirror sign
  kPolarVector,  // component of a polar 3-vector (velocity, acceleration, force)
  kAxialVector,  // component of an axial 3-vector (angular velocity, torque)
  kScalar,       // mirror-invariant scalar (torso upright)
};

const char* toString(EntryKind kind);

struct LayoutEntry {
  std::string block;   // egocentric_state, torso_velocity, torso_upright, imu, force_torque
  std::string source;  // joint name, actuator name or sensor name (e.g. toe_force_front_left)
  EntryKind kind;
  int component;       // 0, 1, 2 for vector components (x, y, z in the torso/site frame); 0 otherwise
};

using ObservationLayout = std::vector<LayoutEntry>;

// The entry's name, block/source/kind/component, e.g. egocentric_state/yaw_front_left/angle/0 (the
// mirror map's observation_names and the sim's observation_layout topic).
std::string entryName(const LayoutEntry& entry);

// A block of the observation: entries [begin, end) all of one block.
struct LayoutBlock {
  std::string name;
  int begin;
  int end;
};

// The layout's blocks in order, one per run of consecutive entries of the same block.
std::vector<LayoutBlock> layoutBlocks(const ObservationLayout& layout);

// What an actuator drives: a joint (one coefficient 1) or a fixed tendon (its joint coefficients).
struct ActuatorInfo {
  std::string name;                                       // e.g. yaw_front_left, lift_front_left
  std::vector<std::pair<std::string, double>> joints;     // (joint name, coefficient)
  double ctrl_min;
  double ctrl_max;
};

}  // namespace quadruped_sim
