#include "quadruped_sim/observation_index.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadruped_sim {
namespace {

// The Move observation's expected group sizes (control-suite quadruped).
constexpr int kHinges = 16;
constexpr int kToes = 4;

const char* nameOf(const mjModel* m, mjtObj type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name != nullptr ? name : "";
}

// The single sensor of a type, or a runtime_error naming what is missing.
int uniqueSensor(const mjModel* m, mjtSensor type, const char* what, const std::string& source) {
  int found = -1;
  for (int i = 0; i < m->nsensor; ++i) {
    if (m->sensor_type[i] != type) continue;
    if (found >= 0) throw std::runtime_error(source + ": more than one " + what + " sensor");
    found = i;
  }
  if (found < 0) throw std::runtime_error(source + ": no " + what + " sensor");
  return found;
}

// All sensors of a type, model order, checked against the expected count.
std::vector<int> sensorsOfType(const mjModel* m, mjtSensor type, int expected, const char* what,
                               const std::string& source) {
  std::vector<int> ids;
  for (int i = 0; i < m->nsensor; ++i) {
    if (m->sensor_type[i] == type) ids.push_back(i);
  }
  if (static_cast<int>(ids.size()) != expected) {
    throw std::runtime_error(source + ": expected " + std::to_string(expected) + " " + what + " sensors, found " +
                             std::to_string(ids.size()));
  }
  return ids;
}

void addVector(ObservationLayout* layout, const char* block, const std::string& source, EntryKind kind) {
  for (int c = 0; c < 3; ++c) layout->push_back(LayoutEntry{block, source, kind, c});
}

}  // namespace

const char* toString(EntryKind kind) {
  switch (kind) {
    case EntryKind::kAngle: return "angle";
    case EntryKind::kVelocity: return "velocity";
    case EntryKind::kActivation: return "activation";
    case EntryKind::kPolarVector: return "polar_vector";
    case EntryKind::kAxialVector: return "axial_vector";
    case EntryKind::kScalar: return "scalar";
  }
  return "unknown";
}

std::string entryName(const LayoutEntry& entry) {
  return entry.block + "/" + entry.source + "/" + toString(entry.kind) + "/" + std::to_string(entry.component);
}

std::vector<LayoutBlock> layoutBlocks(const ObservationLayout& layout) {
  std::vector<LayoutBlock> blocks;
  for (int i = 0; i < static_cast<int>(layout.size()); ++i) {
    if (blocks.empty() || blocks.back().name != layout[i].block) blocks.push_back({layout[i].block, i, i});
    blocks.back().end = i + 1;
  }
  return blocks;
}

ObservationIndex makeObservationIndex(const mjModel* m, const std::string& source) {
  ObservationIndex index;
  // Hinges in model order: the egocentric angles and velocities.
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE) continue;
    index.hinge_joints.push_back(j);
    index.hinge_qpos.push_back(m->jnt_qposadr[j]);
    index.hinge_dof.push_back(m->jnt_dofadr[j]);
  }
  if (static_cast<int>(index.hinge_joints.size()) != kHinges) {
    throw std::runtime_error(source + ": expected " + std::to_string(kHinges) + " hinge joints, found " +
                             std::to_string(index.hinge_joints.size()));
  }
  // Every actuator has an activation (filtered servos), so act[i] belongs to actuator i.
  if (m->na != m->nu) {
    throw std::runtime_error(source + ": expected one activation per actuator, na = " + std::to_string(m->na) +
                             ", nu = " + std::to_string(m->nu));
  }
  index.torso_body = mj_name2id(m, mjOBJ_BODY, "torso");
  if (index.torso_body < 0) throw std::runtime_error(source + ": no body named 'torso'");
  index.velocimeter = uniqueSensor(m, mjSENS_VELOCIMETER, "velocimeter", source);
  index.accelerometer = uniqueSensor(m, mjSENS_ACCELEROMETER, "accelerometer", source);
  index.gyro = uniqueSensor(m, mjSENS_GYRO, "gyro", source);
  index.toe_forces = sensorsOfType(m, mjSENS_FORCE, kToes, "force", source);
  index.toe_torques = sensorsOfType(m, mjSENS_TORQUE, kToes, "torque", source);
  index.size = 2 * kHinges + m->na + 3 + 1 + 6 + 3 * 2 * kToes;
  return index;
}

ObservationLayout makeObservationLayout(const mjModel* m, const ObservationIndex& index) {
  ObservationLayout layout;
  layout.reserve(index.size);
  // egocentric_state: hinge angles, hinge velocities, activations.
  for (int j : index.hinge_joints) layout.push_back({"egocentric_state", nameOf(m, mjOBJ_JOINT, j), EntryKind::kAngle, 0});
  for (int j : index.hinge_joints) {
    layout.push_back({"egocentric_state", nameOf(m, mjOBJ_JOINT, j), EntryKind::kVelocity, 0});
  }
  for (int a = 0; a < m->na; ++a) {
    layout.push_back({"egocentric_state", nameOf(m, mjOBJ_ACTUATOR, a), EntryKind::kActivation, 0});
  }
  addVector(&layout, "torso_velocity", nameOf(m, mjOBJ_SENSOR, index.velocimeter), EntryKind::kPolarVector);
  layout.push_back({"torso_upright", nameOf(m, mjOBJ_BODY, index.torso_body), EntryKind::kScalar, 0});
  addVector(&layout, "imu", nameOf(m, mjOBJ_SENSOR, index.accelerometer), EntryKind::kPolarVector);
  addVector(&layout, "imu", nameOf(m, mjOBJ_SENSOR, index.gyro), EntryKind::kAxialVector);
  for (int s : index.toe_forces) addVector(&layout, "force_torque", nameOf(m, mjOBJ_SENSOR, s), EntryKind::kPolarVector);
  for (int s : index.toe_torques) addVector(&layout, "force_torque", nameOf(m, mjOBJ_SENSOR, s), EntryKind::kAxialVector);
  return layout;
}

void writeObservation(double* obs, const mjModel* m, const mjData* d, const ObservationIndex& index) {
  double* out = obs;
  // egocentric_state
  for (int adr : index.hinge_qpos) *out++ = d->qpos[adr];
  for (int adr : index.hinge_dof) *out++ = d->qvel[adr];
  for (int a = 0; a < m->na; ++a) *out++ = d->act[a];
  // torso_velocity
  const mjtNum* velocimeter = d->sensordata + m->sensor_adr[index.velocimeter];
  for (int c = 0; c < 3; ++c) *out++ = velocimeter[c];
  // torso_upright: world z of the torso's z axis
  *out++ = d->xmat[9 * index.torso_body + 8];
  // imu
  const mjtNum* accelerometer = d->sensordata + m->sensor_adr[index.accelerometer];
  const mjtNum* gyro = d->sensordata + m->sensor_adr[index.gyro];
  for (int c = 0; c < 3; ++c) *out++ = accelerometer[c];
  for (int c = 0; c < 3; ++c) *out++ = gyro[c];
  // force_torque: arcsinh compresses the contact forces' wide range, as the control suite does
  for (int s : index.toe_forces) {
    const mjtNum* force = d->sensordata + m->sensor_adr[s];
    for (int c = 0; c < 3; ++c) *out++ = std::asinh(force[c]);
  }
  for (int s : index.toe_torques) {
    const mjtNum* torque = d->sensordata + m->sensor_adr[s];
    for (int c = 0; c < 3; ++c) *out++ = std::asinh(torque[c]);
  }
}

std::vector<ActuatorInfo> makeActuatorInfo(const mjModel* m) {
  std::vector<ActuatorInfo> actuators;
  actuators.reserve(m->nu);
  for (int i = 0; i < m->nu; ++i) {
    ActuatorInfo info;
    info.name = nameOf(m, mjOBJ_ACTUATOR, i);
    const double gear = m->actuator_gear[6 * i];
    const int target = m->actuator_trnid[2 * i];
    // The actuator length as a linear combination of joint angles.
    if (m->actuator_trntype[i] == mjTRN_JOINT) {
      info.joints.emplace_back(nameOf(m, mjOBJ_JOINT, target), gear);
    } else if (m->actuator_trntype[i] == mjTRN_TENDON) {
      for (int w = m->tendon_adr[target]; w < m->tendon_adr[target] + m->tendon_num[target]; ++w) {
        if (m->wrap_type[w] != mjWRAP_JOINT) {
          throw std::runtime_error("actuator '" + info.name + "' drives tendon '" + nameOf(m, mjOBJ_TENDON, target) +
                                   "', which is not a fixed (joint) tendon");
        }
        info.joints.emplace_back(nameOf(m, mjOBJ_JOINT, m->wrap_objid[w]), gear * m->wrap_prm[w]);
      }
    } else {
      throw std::runtime_error("actuator '" + info.name + "' has a transmission other than joint or tendon");
    }
    // Unlimited controls have the whole real line.
    const bool limited = m->actuator_ctrllimited[i] != 0;
    info.ctrl_min = limited ? m->actuator_ctrlrange[2 * i] : -std::numeric_limits<double>::infinity();
    info.ctrl_max = limited ? m->actuator_ctrlrange[2 * i + 1] : std::numeric_limits<double>::infinity();
    actuators.push_back(info);
  }
  return actuators;
}

}  // namespace quadruped_sim
