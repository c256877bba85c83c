#include "quadruped_symmetry/move_mirror.h"

#include <map>
#include <stdexcept>

namespace quadruped_symmetry {
namespace {

EntryRule toRule(quadruped_sim::EntryKind kind) {
  switch (kind) {
    case quadruped_sim::EntryKind::kAngle: return EntryRule::kJointAngle;
    case quadruped_sim::EntryKind::kVelocity: return EntryRule::kJointVelocity;
    case quadruped_sim::EntryKind::kActivation: return EntryRule::kActuatorActivation;
    case quadruped_sim::EntryKind::kPolarVector: return EntryRule::kPolarComponent;
    case quadruped_sim::EntryKind::kAxialVector: return EntryRule::kAxialComponent;
    case quadruped_sim::EntryKind::kScalar: return EntryRule::kInvariant;
  }
  throw std::invalid_argument("observation layout: unknown entry kind " + std::to_string(static_cast<int>(kind)));
}

// Signed permutations are assembled entry by entry; every entry starts as the identity.
struct MapBuilder {
  explicit MapBuilder(int n) : perm(n), sign(n, 1) {
    for (int i = 0; i < n; ++i) perm[i] = i;
  }
  std::vector<int> perm;
  std::vector<int> sign;
  SignedPermutation build(const char* what) {
    SignedPermutation map(perm, sign);
    if (!map.isInvolution()) throw std::logic_error(std::string("the ") + what + " mirror is not an involution");
    return map;
  }
};

std::string nameOf(const mjModel* m, mjtObj type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name ? name : "";
}

}  // namespace

std::vector<MirrorEntry> toMirrorEntries(const quadruped_sim::ObservationLayout& layout) {
  std::vector<MirrorEntry> entries;
  entries.reserve(layout.size());
  for (const quadruped_sim::LayoutEntry& e : layout) {
    entries.push_back({quadruped_sim::entryName(e), e.source, toRule(e.kind), e.component});
  }
  return entries;
}

std::vector<ActuatorDrive> toActuatorDrives(const std::vector<quadruped_sim::ActuatorInfo>& actuators) {
  std::vector<ActuatorDrive> drives;
  drives.reserve(actuators.size());
  for (const quadruped_sim::ActuatorInfo& a : actuators) drives.push_back({a.name, a.joints, a.ctrl_min, a.ctrl_max});
  return drives;
}

SagittalMirror deriveMoveMirror(const quadruped_sim::MoveEnv& env, const std::string& urdf_path,
                                const SagittalMirrorOptions& options) {
  const std::string path = urdf_path.empty() ? quadruped_sim::defaultUrdfPath() : urdf_path;
  return deriveSagittalMirror(loadUrdfFile(path, options.joints.base_link), toMirrorEntries(env.layout()),
                              toActuatorDrives(env.actuators()), options);
}

SagittalMirror deriveMoveMirrorFromUrdfString(const quadruped_sim::MoveEnv& env, const std::string& urdf_xml,
                                              const std::string& source, const SagittalMirrorOptions& options) {
  return deriveSagittalMirror(loadUrdfString(urdf_xml, options.joints.base_link, source),
                              toMirrorEntries(env.layout()), toActuatorDrives(env.actuators()), options);
}

SagittalMirror deriveMoveMirror(const std::string& urdf_path, const std::string& model_path,
                                const SagittalMirrorOptions& options) {
  quadruped_sim::MoveEnvConfig config;
  config.model_path = model_path;
  const quadruped_sim::MoveEnv env(config);
  return deriveMoveMirror(env, urdf_path, options);
}

PhysicsStateMirror::PhysicsStateMirror(const mjModel* m, const SagittalMirror& mirror) {
  MapBuilder qpos(m->nq), qvel(m->nv), act(m->na);
  std::map<std::string, int> joint_index;
  for (std::size_t i = 0; i < mirror.joint_names.size(); ++i) joint_index[mirror.joint_names[i]] = static_cast<int>(i);

  // Joints: the free joint reflects its pose and twist, hinges and slides follow the joint mirror.
  for (int j = 0; j < m->njnt; ++j) {
    const int qa = m->jnt_qposadr[j];
    const int va = m->jnt_dofadr[j];
    const std::string name = nameOf(m, mjOBJ_JOINT, j);
    if (m->jnt_type[j] == mjJNT_FREE) {
      qpos.sign[qa + 1] = -1;                            // position y
      qpos.sign[qa + 4] = qpos.sign[qa + 6] = -1;        // quaternion x, z (w, y keep)
      qvel.sign[va + 1] = -1;                            // linear velocity y (world frame)
      qvel.sign[va + 3] = qvel.sign[va + 5] = -1;        // angular velocity x, z (body frame, axial)
      continue;
    }
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) {
      throw std::invalid_argument("MuJoCo joint '" + name + "' is a ball joint; the state mirror handles free, hinge and slide joints");
    }
    const auto it = joint_index.find(name);
    if (it == joint_index.end()) {
      throw std::invalid_argument("MuJoCo joint '" + name + "' is not a movable joint of the URDF the mirror was derived from");
    }
    // The angle mirrors about the URDF's zero, which must be MuJoCo's zero too.
    if (m->qpos0[qa] != 0.0) {
      throw std::invalid_argument("MuJoCo joint '" + name + "' has qpos0 = " + std::to_string(m->qpos0[qa]) +
                                  " (a ref attribute); the mirror needs zero-angle references");
    }
    const int c = mirror.joints.perm()[it->second];
    const int other = mj_name2id(m, mjOBJ_JOINT, mirror.joint_names[c].c_str());
    if (other < 0) {
      throw std::invalid_argument("MuJoCo model has joint '" + name + "' but not its counterpart '" +
                                  mirror.joint_names[c] + "'");
    }
    qpos.perm[qa] = m->jnt_qposadr[other];
    qpos.sign[qa] = mirror.joints.sign()[it->second];
    qvel.perm[va] = m->jnt_dofadr[other];
    qvel.sign[va] = qpos.sign[qa];
  }

  // Activations: the stateful actuators are MuJoCo 2.2's last na, in actuator order.
  for (std::size_t i = 0; i < mirror.action_names.size(); ++i) {
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, mirror.action_names[i].c_str());
    const int b = mj_name2id(m, mjOBJ_ACTUATOR, mirror.action_names[mirror.action.perm()[i]].c_str());
    if (a < 0 || b < 0) {
      throw std::invalid_argument("MuJoCo model lacks actuator '" + mirror.action_names[a < 0 ? i : mirror.action.perm()[i]] + "'");
    }
    const int first_stateful = m->nu - m->na;
    if ((a >= first_stateful) != (b >= first_stateful)) {
      throw std::invalid_argument("actuators '" + mirror.action_names[i] + "' and its counterpart differ in having an activation");
    }
    if (a < first_stateful) continue;
    act.perm[a - first_stateful] = b - first_stateful;
    act.sign[a - first_stateful] = mirror.action.sign()[i];
  }
  qpos_ = qpos.build("qpos");
  qvel_ = qvel.build("qvel");
  act_ = act.build("act");
}

quadruped_sim::PhysicsState PhysicsStateMirror::apply(const quadruped_sim::PhysicsState& in) const {
  if (static_cast<int>(in.qpos.size()) != qpos_.size() || static_cast<int>(in.qvel.size()) != qvel_.size() ||
      static_cast<int>(in.act.size()) != act_.size() ||
      (!in.qacc_warmstart.empty() && static_cast<int>(in.qacc_warmstart.size()) != qvel_.size())) {
    throw std::invalid_argument("PhysicsStateMirror: state sizes (" + std::to_string(in.qpos.size()) + ", " +
                                std::to_string(in.qvel.size()) + ", " + std::to_string(in.act.size()) +
                                ") do not match the model (" + std::to_string(qpos_.size()) + ", " +
                                std::to_string(qvel_.size()) + ", " + std::to_string(act_.size()) + ")");
  }
  quadruped_sim::PhysicsState out;
  out.time = in.time;
  out.qpos.resize(in.qpos.size());
  out.qvel.resize(in.qvel.size());
  out.act.resize(in.act.size());
  qpos_.apply(out.qpos.data(), in.qpos.data());
  qvel_.apply(out.qvel.data(), in.qvel.data());
  act_.apply(out.act.data(), in.act.data());
  // The warm start is a generalized acceleration: it mirrors like qvel.
  if (!in.qacc_warmstart.empty()) {
    out.qacc_warmstart.resize(in.qacc_warmstart.size());
    qvel_.apply(out.qacc_warmstart.data(), in.qacc_warmstart.data());
  }
  return out;
}

}  // namespace quadruped_symmetry
