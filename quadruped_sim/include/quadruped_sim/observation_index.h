// Where each of the 78 Move observation values lives in mjModel/mjData, found once from the model so
// that building an observation per step is a handful of indexed copies (no name look-ups, no allocation).
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "quadruped_sim/observation_layout.h"

namespace quadruped_sim {

struct ObservationIndex {
  std::vector<int> hinge_joints;   // joint ids of the hinges, model order (16)
  std::vector<int> hinge_qpos;     // their qpos addresses
  std::vector<int> hinge_dof;      // their dof addresses
  int torso_body = -1;             // body whose xmat gives torso_upright
  int velocimeter = -1;            // sensor ids
  int accelerometer = -1;
  int gyro = -1;
  std::vector<int> toe_forces;     // force sensors, model order (4)
  std::vector<int> toe_torques;    // torque sensors, model order (4)
  int size = 0;                    // 78 for the quadruped
};

// Finds the observed quantities; throws std::runtime_error naming what the model lacks (source names the
// model in the message, e.g. its path).
ObservationIndex makeObservationIndex(const mjModel* m, const std::string& source);

// Names and kinds of every observation entry, in observation order.
ObservationLayout makeObservationLayout(const mjModel* m, const ObservationIndex& index);

// Writes the observation of d (as of its last forward pass) to obs[0 .. index.size).
void writeObservation(double* obs, const mjModel* m, const mjData* d, const ObservationIndex& index);

// What each actuator drives, read from the model's transmissions (joint, or fixed tendon).
std::vector<ActuatorInfo> makeActuatorInfo(const mjModel* m);

}  // namespace quadruped_sim
