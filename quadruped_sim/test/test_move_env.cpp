// The Move environment: layout, reset, stepping, refusals, episode ends, divergence, determinism,
// state round trips and model loading.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "quadruped_sim/move_env.h"
#include "quadruped_sim/move_reward.h"

namespace quadruped_sim {
namespace {

constexpr int kHinges = 16;
constexpr int kVelocityX = 44;  // observation index of the velocimeter x
constexpr int kUpright = 47;

std::vector<double> randomAction(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> a(MoveEnv::kActionSize);
  for (double& x : a) x = u(*rng);
  return a;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// A state standing the robot upright (identity orientation) just above the floor.
PhysicsState uprightState(const MoveEnv& env, double height) {
  PhysicsState s = env.state();
  std::fill(s.qpos.begin(), s.qpos.end(), 0.0);
  s.qpos[2] = height;
  s.qpos[3] = 1.0;
  std::fill(s.qvel.begin(), s.qvel.end(), 0.0);
  std::fill(s.act.begin(), s.act.end(), 0.0);
  s.qacc_warmstart.clear();
  return s;
}

void expectMessageHas(const std::exception& e, const std::string& part) {
  EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message '" << e.what() << "' lacks '" << part << "'";
}

// A fresh temporary directory (removed by the caller's TearDown if wanted; tiny).
std::string makeTempDir() {
  char pattern[] = "/tmp/quadruped_sim_test_XXXXXX";
  const char* dir = mkdtemp(pattern);
  if (dir == nullptr) throw std::runtime_error("mkdtemp failed");
  return dir;
}

void copyFile(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  std::ofstream out(to, std::ios::binary);
  out << in.rdbuf();
  if (!in.good() || !out.good()) throw std::runtime_error("copy " + from + " -> " + to + " failed");
}

TEST(MoveEnvModel, SizesAndNames) {
  MoveEnv env(MoveEnvConfig{});
  const mjModel* m = env.model();
  EXPECT_EQ(m->nq, 23);
  EXPECT_EQ(m->nv, 22);
  EXPECT_EQ(m->nu, 12);
  EXPECT_EQ(m->na, 12);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.005);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  EXPECT_EQ(m->opt.solver, mjSOL_NEWTON);
  EXPECT_EQ(m->opt.iterations, 100);
  EXPECT_DOUBLE_EQ(m->opt.tolerance, 1e-8);
  EXPECT_EQ(m->opt.cone, mjCONE_PYRAMIDAL);
  double mass = 0.0;
  for (int b = 0; b < m->nbody; ++b) mass += m->body_mass[b];
  EXPECT_NEAR(mass, 107.1, 0.2);
  // Sensors, sites, tendons and equalities the other packages look up by name.
  for (const char* s : {"velocimeter", "accelerometer", "gyro", "toe_force_front_left", "toe_torque_back_left"}) {
    EXPECT_GE(mj_name2id(m, mjOBJ_SENSOR, s), 0) << s;
  }
  for (const char* s : {"torso", "toe_front_left", "toe_front_right", "toe_back_right", "toe_back_left"}) {
    EXPECT_GE(mj_name2id(m, mjOBJ_SITE, s), 0) << s;
  }
  for (const char* t : {"coupling_front_left", "lift_back_right", "extend_front_right"}) {
    EXPECT_GE(mj_name2id(m, mjOBJ_TENDON, t), 0) << t;
  }
  EXPECT_EQ(m->neq, 4);
}

// Every geom collides as in the control suite's quadruped.xml (dm_control/suite): contype and
// conaffinity 1 (its defaults; the eyes too), condim 1 for the robot's geoms (the "body" class) and
// 3 for the floor, MuJoCo's default friction but for the toes' 1.5, no margin or gap, no contact
// pairs or exclusions. A geom added, renamed or filtered out of contacts fails here by name.
TEST(MoveEnvModel, CollisionPropertiesAreTheSuites) {
  struct Expected {
    std::string name;
    int condim;
    double sliding_friction;
  };
  std::vector<Expected> expected{{"floor", 3, 1.0}, {"torso", 1, 1.0}, {"eye_left", 1, 1.0}, {"eye_right", 1, 1.0}};
  for (const char* leg : {"front_left", "front_right", "back_right", "back_left"}) {
    for (const char* part : {"thigh_", "shin_", "foot_"}) expected.push_back({std::string(part) + leg, 1, 1.0});
    expected.push_back({std::string("toe_") + leg, 1, 1.5});
  }
  MoveEnv env(MoveEnvConfig{});
  const mjModel* m = env.model();
  EXPECT_EQ(m->ngeom, static_cast<int>(expected.size()));
  EXPECT_EQ(m->npair, 0);
  EXPECT_EQ(m->nexclude, 0);
  for (const Expected& e : expected) {
    const int g = mj_name2id(m, mjOBJ_GEOM, e.name.c_str());
    ASSERT_GE(g, 0) << e.name;
    EXPECT_EQ(m->geom_contype[g], 1) << e.name;
    EXPECT_EQ(m->geom_conaffinity[g], 1) << e.name;
    EXPECT_EQ(m->geom_condim[g], e.condim) << e.name;
    EXPECT_DOUBLE_EQ(m->geom_friction[3 * g], e.sliding_friction) << e.name;
    EXPECT_DOUBLE_EQ(m->geom_friction[3 * g + 1], 0.005) << e.name;
    EXPECT_DOUBLE_EQ(m->geom_friction[3 * g + 2], 0.0001) << e.name;
    EXPECT_DOUBLE_EQ(m->geom_margin[g], 0.0) << e.name;
    EXPECT_DOUBLE_EQ(m->geom_gap[g], 0.0) << e.name;
    EXPECT_EQ(m->geom_priority[g], 0) << e.name;
    EXPECT_DOUBLE_EQ(m->geom_solref[mjNREF * g], 0.01) << e.name;
    EXPECT_DOUBLE_EQ(m->geom_solref[mjNREF * g + 1], 1.0) << e.name;
    EXPECT_DOUBLE_EQ(m->geom_solimp[mjNIMP * g], 0.9) << e.name;
    EXPECT_DOUBLE_EQ(m->geom_solimp[mjNIMP * g + 1], 0.99) << e.name;
    EXPECT_DOUBLE_EQ(m->geom_solimp[mjNIMP * g + 2], 0.003) << e.name;
  }
}

// A robot lying on its face touches the floor with its eyes, as the suite's does.
TEST(MoveEnvModel, EyesTouchTheFloorFaceDown) {
  MoveEnv env(MoveEnvConfig{});
  PhysicsState s = uprightState(env, 0.0);
  // Pitched 90 degrees nose down about y (w, x, y, z), torso centre 0.29 m up: the eyes' front ends
  // (x = 0.31 in the torso frame) sink 2 cm into the floor.
  s.qpos[3] = std::cos(M_PI / 4);
  s.qpos[5] = std::sin(M_PI / 4);
  s.qpos[2] = 0.29;
  env.setState(s);
  const mjModel* m = env.model();
  const mjData* d = env.data();
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  std::set<std::string> touching;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int other = con.geom1 == floor ? con.geom2 : con.geom2 == floor ? con.geom1 : -1;
    if (other >= 0) touching.insert(mj_id2name(m, mjOBJ_GEOM, other));
  }
  EXPECT_TRUE(touching.count("eye_left")) << "eye_left does not touch the floor";
  EXPECT_TRUE(touching.count("eye_right")) << "eye_right does not touch the floor";
}

TEST(MoveEnvModel, FloorGrowsWithTheTaskSpeed) {
  MoveEnvConfig config;
  MoveEnv walk(config);
  config.task = Task::kRun;
  MoveEnv run(config);
  const int floor = mj_name2id(walk.model(), mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  EXPECT_DOUBLE_EQ(walk.model()->geom_size[3 * floor], 10.0);
  EXPECT_DOUBLE_EQ(walk.model()->geom_size[3 * floor + 1], 10.0);
  EXPECT_DOUBLE_EQ(run.model()->geom_size[3 * floor], 100.0);
  EXPECT_DOUBLE_EQ(run.model()->geom_size[3 * floor + 1], 100.0);
}

TEST(MoveEnvLayout, SizeBlocksAndKinds) {
  MoveEnv env(MoveEnvConfig{});
  const ObservationLayout& layout = env.layout();
  ASSERT_EQ(static_cast<int>(layout.size()), MoveEnv::kObservationSize);

  // A few fixed points of the reference order.
  EXPECT_EQ(layout[0].source, "yaw_front_left");
  EXPECT_EQ(layout[0].kind, EntryKind::kAngle);
  EXPECT_EQ(layout[3].source, "ankle_front_left");
  EXPECT_EQ(layout[8].source, "yaw_back_right");
  EXPECT_EQ(layout[15].source, "ankle_back_left");
  EXPECT_EQ(layout[16].source, "yaw_front_left");
  EXPECT_EQ(layout[16].kind, EntryKind::kVelocity);
  EXPECT_EQ(layout[32].source, "yaw_front_left");
  EXPECT_EQ(layout[32].kind, EntryKind::kActivation);
  EXPECT_EQ(layout[33].source, "lift_front_left");
  EXPECT_EQ(layout[34].source, "extend_front_left");
  EXPECT_EQ(layout[43].source, "extend_back_left");
  EXPECT_EQ(layout[kVelocityX].block, "torso_velocity");
  EXPECT_EQ(layout[kVelocityX].source, "velocimeter");
  EXPECT_EQ(layout[kVelocityX].kind, EntryKind::kPolarVector);
  EXPECT_EQ(layout[kVelocityX + 1].component, 1);
  EXPECT_EQ(layout[kUpright].block, "torso_upright");
  EXPECT_EQ(layout[kUpright].kind, EntryKind::kScalar);
  EXPECT_EQ(layout[48].source, "accelerometer");
  EXPECT_EQ(layout[48].kind, EntryKind::kPolarVector);
  EXPECT_EQ(layout[51].source, "gyro");
  EXPECT_EQ(layout[51].kind, EntryKind::kAxialVector);
  EXPECT_EQ(layout[53].component, 2);
  EXPECT_EQ(layout[54].source, "toe_force_front_left");
  EXPECT_EQ(layout[54].kind, EntryKind::kPolarVector);
  EXPECT_EQ(layout[63].source, "toe_force_back_left");
  EXPECT_EQ(layout[66].source, "toe_torque_front_left");
  EXPECT_EQ(layout[66].kind, EntryKind::kAxialVector);
  EXPECT_EQ(layout[77].source, "toe_torque_back_left");
  EXPECT_EQ(layout[77].component, 2);

  // Every hinge appears once as an angle and once as a velocity; every actuator once as an activation.
  std::multiset<std::string> angles, velocities, activations;
  int egocentric = 0;
  for (const LayoutEntry& e : layout) {
    if (e.block == "egocentric_state") ++egocentric;
    if (e.kind == EntryKind::kAngle) angles.insert(e.source);
    if (e.kind == EntryKind::kVelocity) velocities.insert(e.source);
    if (e.kind == EntryKind::kActivation) activations.insert(e.source);
  }
  EXPECT_EQ(egocentric, 44);
  EXPECT_EQ(angles.size(), 16u);
  EXPECT_EQ(std::set<std::string>(angles.begin(), angles.end()).size(), 16u);
  EXPECT_EQ(angles, velocities);
  EXPECT_EQ(activations.size(), 12u);
  EXPECT_EQ(std::set<std::string>(activations.begin(), activations.end()).size(), 12u);
  EXPECT_STREQ(toString(EntryKind::kAxialVector), "axial_vector");
}

TEST(MoveEnvLayout, NamesAndBlockRanges) {
  MoveEnv env(MoveEnvConfig{});
  const ObservationLayout& layout = env.layout();
  EXPECT_EQ(entryName(layout[0]), "egocentric_state/yaw_front_left/angle/0");
  EXPECT_EQ(entryName(layout[16]), "egocentric_state/yaw_front_left/velocity/0");
  EXPECT_EQ(entryName(layout[kVelocityX + 1]), "torso_velocity/velocimeter/polar_vector/1");
  EXPECT_EQ(entryName(layout[kUpright]), "torso_upright/torso/scalar/0");
  EXPECT_EQ(entryName(layout[77]), "force_torque/toe_torque_back_left/axial_vector/2");
  std::set<std::string> names;
  for (const LayoutEntry& e : layout) names.insert(entryName(e));
  EXPECT_EQ(names.size(), layout.size()) << "two entries share a name";

  const std::vector<LayoutBlock> blocks = layoutBlocks(layout);
  ASSERT_EQ(blocks.size(), 5u);
  const std::vector<std::tuple<std::string, int, int>> expected = {
      {"egocentric_state", 0, 44}, {"torso_velocity", 44, 47}, {"torso_upright", 47, 48}, {"imu", 48, 54},
      {"force_torque", 54, 78}};
  for (size_t b = 0; b < blocks.size(); ++b) {
    EXPECT_EQ(std::make_tuple(blocks[b].name, blocks[b].begin, blocks[b].end), expected[b]) << "block " << b;
  }
}

TEST(MoveEnvLayout, ActuatorsFromTheTransmissions) {
  MoveEnv env(MoveEnvConfig{});
  const std::vector<ActuatorInfo>& actuators = env.actuators();
  ASSERT_EQ(actuators.size(), 12u);
  const char* legs[] = {"front_left", "front_right", "back_right", "back_left"};
  for (int leg = 0; leg < 4; ++leg) {
    const std::string l = legs[leg];
    const ActuatorInfo& yaw = actuators[3 * leg];
    const ActuatorInfo& lift = actuators[3 * leg + 1];
    const ActuatorInfo& extend = actuators[3 * leg + 2];
    EXPECT_EQ(yaw.name, "yaw_" + l);
    ASSERT_EQ(yaw.joints.size(), 1u);
    EXPECT_EQ(yaw.joints[0].first, "yaw_" + l);
    EXPECT_DOUBLE_EQ(yaw.joints[0].second, 1.0);
    EXPECT_DOUBLE_EQ(yaw.ctrl_min, -1.0);
    EXPECT_DOUBLE_EQ(yaw.ctrl_max, 1.0);
    EXPECT_EQ(lift.name, "lift_" + l);
    ASSERT_EQ(lift.joints.size(), 2u);
    EXPECT_EQ(lift.joints[0], std::make_pair("pitch_" + l, 0.5));
    EXPECT_EQ(lift.joints[1], std::make_pair("ankle_" + l, -0.5));
    EXPECT_DOUBLE_EQ(lift.ctrl_min, -1.0);
    EXPECT_DOUBLE_EQ(lift.ctrl_max, 1.1);
    EXPECT_EQ(extend.name, "extend_" + l);
    ASSERT_EQ(extend.joints.size(), 3u);
    EXPECT_EQ(extend.joints[0], std::make_pair("pitch_" + l, 0.25));
    EXPECT_EQ(extend.joints[1], std::make_pair("knee_" + l, -0.5));
    EXPECT_EQ(extend.joints[2], std::make_pair("ankle_" + l, 0.25));
    EXPECT_DOUBLE_EQ(extend.ctrl_min, -0.8);
    EXPECT_DOUBLE_EQ(extend.ctrl_max, 0.8);
  }
}

TEST(MoveEnvReset, RandomOrientationLiftedUntilFree) {
  MoveEnv env(MoveEnvConfig{});
  int upside_down = 0;
  double upright_sum = 0.0;
  const int episodes = 100;
  for (uint64_t seed = 0; seed < episodes; ++seed) {
    const TimeStep t = env.reset(seed);
    EXPECT_TRUE(t.first);
    EXPECT_FALSE(t.last);
    EXPECT_EQ(t.step_index, 0);
    EXPECT_EQ(t.reward, 0.0);
    EXPECT_EQ(t.discount, 1.0);
    ASSERT_EQ(static_cast<int>(t.observation.size()), MoveEnv::kObservationSize);
    const mjData* d = env.data();
    EXPECT_EQ(d->qpos[0], 0.0);
    EXPECT_EQ(d->qpos[1], 0.0);
    const double norm = std::sqrt(d->qpos[3] * d->qpos[3] + d->qpos[4] * d->qpos[4] + d->qpos[5] * d->qpos[5] +
                                  d->qpos[6] * d->qpos[6]);
    EXPECT_NEAR(norm, 1.0, 1e-12);
    for (int i = 7; i < env.model()->nq; ++i) EXPECT_EQ(d->qpos[i], 0.0);
    for (int i = 0; i < env.model()->nv; ++i) EXPECT_EQ(d->qvel[i], 0.0);
    for (int i = 0; i < env.model()->na; ++i) EXPECT_EQ(d->act[i], 0.0);
    EXPECT_EQ(d->ncon, 0);
    // the lowest free height on the 1 cm grid: 1 cm lower touches
    const double z = d->qpos[2];
    EXPECT_NEAR(z * 100.0, std::round(z * 100.0), 1e-9);
    if (z > 0.0) {
      PhysicsState lower = env.state();
      lower.qpos[2] = z - 0.01;
      env.setState(lower);
      EXPECT_GT(env.data()->ncon, 0) << "seed " << seed << " z " << z;
    }
    upright_sum += t.observation[kUpright];
    if (t.observation[kUpright] < 0.0) ++upside_down;
  }
  // uniform rotations: the torso z axis is uniform on the sphere, so upright is uniform on [-1, 1]
  EXPECT_NEAR(upright_sum / episodes, 0.0, 0.2);
  EXPECT_GT(upside_down, 30);
  EXPECT_LT(upside_down, 70);
  // different seeds, different starts
  const TimeStep a = env.reset(1);
  const TimeStep b = env.reset(2);
  EXPECT_NE(a.observation[kUpright], b.observation[kUpright]);
}

TEST(MoveEnvStep, ObservationMatchesTheModelByName) {
  MoveEnv env(MoveEnvConfig{});
  env.reset(7);
  std::mt19937_64 rng(3);
  TimeStep t;
  for (int i = 0; i < 30; ++i) t = env.step(randomAction(&rng));
  const mjModel* m = env.model();
  const mjData* d = env.data();
  for (int i = 0; i < kHinges; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, env.layout()[i].source.c_str());
    EXPECT_EQ(t.observation[i], d->qpos[m->jnt_qposadr[j]]) << i;
    EXPECT_EQ(t.observation[kHinges + i], d->qvel[m->jnt_dofadr[j]]) << i;
  }
  for (int i = 0; i < m->na; ++i) EXPECT_EQ(t.observation[2 * kHinges + i], d->act[i]);
  const auto sensor = [&](const char* name) { return d->sensordata + m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, name)]; };
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(t.observation[kVelocityX + c], sensor("velocimeter")[c]);
    EXPECT_EQ(t.observation[48 + c], sensor("accelerometer")[c]);
    EXPECT_EQ(t.observation[51 + c], sensor("gyro")[c]);
    EXPECT_EQ(t.observation[54 + c], std::asinh(sensor("toe_force_front_left")[c]));
    EXPECT_EQ(t.observation[60 + c], std::asinh(sensor("toe_force_back_right")[c]));
    EXPECT_EQ(t.observation[66 + c], std::asinh(sensor("toe_torque_front_left")[c]));
    EXPECT_EQ(t.observation[75 + c], std::asinh(sensor("toe_torque_back_left")[c]));
  }
  EXPECT_EQ(t.observation[kUpright], d->xmat[9 * mj_name2id(m, mjOBJ_BODY, "torso") + 8]);
  EXPECT_EQ(t.reward, moveReward(t.observation[kUpright], t.observation[kVelocityX], 0.5));
  EXPECT_EQ(t.step_index, 30);
  EXPECT_EQ(env.stepIndex(), 30);
  EXPECT_NEAR(d->time, 30 * 0.02, 1e-9);
  // observe() sees the same state: positions, velocities and upright agree exactly
  const TimeStep o = env.observe();
  for (int i = 0; i <= kUpright; ++i) EXPECT_EQ(o.observation[i], t.observation[i]) << i;
}

MoveEnvConfig rawActions() {
  MoveEnvConfig config;
  config.action_space = ActionSpace::kRaw;
  return config;
}

TEST(MoveEnvStep, IsFourPlainMuJoCoStepsPerAction) {
  // The env's step2 / steps / step1 order must advance the state exactly as ctrl + 4 x mj_step does
  // (raw actions: the control is the clipped action itself).
  MoveEnv env(rawActions());
  env.reset(12);
  char error[1000] = "";
  mjModel* m = mj_loadXML(env.config().model_path.c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  mjData* normalised = mj_makeData(m);
  const PhysicsState start = env.state();
  std::copy(start.qpos.begin(), start.qpos.end(), d->qpos);
  // (the reset's forward passes left a solver warm start; the raw loop starts from the same)
  std::copy(start.qacc_warmstart.begin(), start.qacc_warmstart.end(), d->qacc_warmstart);
  std::mt19937_64 rng(13);
  bool same = true;
  for (int i = 0; i < 50 && same; ++i) {
    const std::vector<double> action = randomAction(&rng);
    env.step(action);
    for (int k = 0; k < m->nu; ++k) d->ctrl[k] = std::min(std::max(action[k], m->actuator_ctrlrange[2 * k]), m->actuator_ctrlrange[2 * k + 1]);
    for (int k = 0; k < 4; ++k) mj_step(m, d);
    // The env ends with the position stage, whose kinematics normalise the free joint's quaternion in
    // place (the raw loop does so at the start of its next step): compare after the same pass.
    mj_copyData(normalised, m, d);
    mj_kinematics(m, normalised);
    const PhysicsState s = env.state();
    same = sameBits(s.qpos, std::vector<double>(normalised->qpos, normalised->qpos + m->nq)) &&
           sameBits(s.qvel, std::vector<double>(d->qvel, d->qvel + m->nv)) &&
           sameBits(s.act, std::vector<double>(d->act, d->act + m->na)) && s.time == d->time;
    EXPECT_TRUE(same) << "step " << i;
  }
  mj_deleteData(normalised);
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(MoveEnvStep, RunRewardUsesFiveMetresPerSecond) {
  MoveEnvConfig config;
  config.task = Task::kRun;
  MoveEnv env(config);
  env.reset(4);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20; ++i) {
    const TimeStep t = env.step(randomAction(&rng));
    EXPECT_EQ(t.reward, moveReward(t.observation[kUpright], t.observation[kVelocityX], 5.0));
  }
}

TEST(MoveEnvStep, StandingUprightEarnsAboutHalf) {
  MoveEnv env(MoveEnvConfig{});
  env.reset(0);
  env.setState(uprightState(env, 0.6));
  const std::vector<double> zero(MoveEnv::kActionSize, 0.0);
  double sum = 0.0;
  int count = 0;
  TimeStep t;
  for (int i = 1; i <= 400; ++i) {
    t = env.step(zero);
    if (i > 200) {
      sum += t.reward;
      ++count;
    }
  }
  EXPECT_GT(sum / count, 0.45);
  EXPECT_LT(sum / count, 0.55);
  EXPECT_GT(t.observation[kUpright], 0.99);
  EXPECT_LT(std::abs(t.observation[kVelocityX]), 0.05);
  // resting on its toes: the torso well above the floor
  EXPECT_GT(env.data()->qpos[2], 0.3);
}

TEST(MoveEnvStep, RawActionsAreClippedToTheControlRanges) {
  MoveEnv wild(rawActions());
  MoveEnv clipped(rawActions());
  wild.reset(11);
  clipped.reset(11);
  std::vector<double> big(MoveEnv::kActionSize), at_limit(MoveEnv::kActionSize);
  for (int i = 0; i < MoveEnv::kActionSize; ++i) {
    const bool high = i % 2 == 0;
    big[i] = high ? 1e3 : -1e3;
    at_limit[i] = high ? wild.actuators()[i].ctrl_max : wild.actuators()[i].ctrl_min;
  }
  for (int k = 0; k < 10; ++k) {
    const TimeStep a = wild.step(big);
    const TimeStep b = clipped.step(at_limit);
    ASSERT_TRUE(sameBits(a.observation, b.observation)) << "step " << k;
  }
  for (int i = 0; i < MoveEnv::kActionSize; ++i) EXPECT_EQ(wild.data()->ctrl[i], at_limit[i]);
}

TEST(MoveEnvStep, CanonicalActionsSpanEachActuatorsRangeFromMinusOneToOne) {
  MoveEnvConfig config;
  config.action_space = ActionSpace::kCanonical;
  MoveEnv env(config);
  env.reset(11);
  const std::vector<ActuatorInfo>& actuators = env.actuators();
  // -1, 1, 0 and beyond the box: the range's ends, its midpoint, and clipping at the ends.
  for (const double a : {-1.0, 1.0, 0.0, 3.0, -7.0, 0.5}) {
    env.step(std::vector<double>(MoveEnv::kActionSize, a));
    for (int i = 0; i < MoveEnv::kActionSize; ++i) {
      const double lo = actuators[i].ctrl_min, hi = actuators[i].ctrl_max;
      const double clipped = std::min(1.0, std::max(-1.0, a));
      EXPECT_NEAR(env.data()->ctrl[i], lo + (clipped + 1.0) / 2.0 * (hi - lo), 1e-12) << actuators[i].name << " a=" << a;
    }
  }
  // The lift actuators' [-1, 1.1] and the extend actuators' [-0.8, 0.8] are covered end to end.
  env.step(std::vector<double>(MoveEnv::kActionSize, 1.0));
  for (int i = 0; i < MoveEnv::kActionSize; ++i) EXPECT_DOUBLE_EQ(env.data()->ctrl[i], actuators[i].ctrl_max);
}

TEST(MoveEnvStep, AnUnknownActionSpaceIsRefusedByName) {
  EXPECT_EQ(MoveEnvConfig().action_space, ActionSpace::kCanonical);  // the default, as Acme learns
  EXPECT_EQ(parseActionSpace("canonical"), ActionSpace::kCanonical);
  EXPECT_EQ(parseActionSpace("raw"), ActionSpace::kRaw);
  try {
    parseActionSpace("normalised");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'normalised'"), std::string::npos) << e.what();
  }
}

TEST(MoveEnvStep, RefusesBadActionsAndKeepsWorking) {
  MoveEnv env(MoveEnvConfig{});
  env.reset(2);
  std::mt19937_64 rng(9);
  for (int i = 0; i < 5; ++i) env.step(randomAction(&rng));
  const PhysicsState before = env.state();

  std::vector<double> action = randomAction(&rng);
  try {
    env.step(action.data(), 11);
    FAIL() << "11 entries accepted";
  } catch (const std::invalid_argument& e) {
    expectMessageHas(e, "11");
    expectMessageHas(e, "12");
  }
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    std::vector<double> poisoned = action;
    poisoned[5] = bad;
    try {
      env.step(poisoned);
      FAIL() << "non-finite action accepted";
    } catch (const std::invalid_argument& e) {
      expectMessageHas(e, "action[5]");
    }
  }
  EXPECT_THROW(env.step(std::vector<double>(13, 0.0)), std::invalid_argument);
  EXPECT_THROW(env.step(nullptr, 12), std::invalid_argument);

  // nothing moved
  const PhysicsState after = env.state();
  EXPECT_TRUE(sameBits(before.qpos, after.qpos));
  EXPECT_TRUE(sameBits(before.qvel, after.qvel));
  EXPECT_TRUE(sameBits(before.act, after.act));
  EXPECT_EQ(before.time, after.time);
  EXPECT_EQ(env.stepIndex(), 5);
  // and it still steps
  const TimeStep t = env.step(action);
  EXPECT_EQ(t.step_index, 6);
  EXPECT_FALSE(t.last);
}

TEST(MoveEnvEpisode, EndsWithTruncationAtTheTimeLimit) {
  MoveEnv env(MoveEnvConfig{});
  EXPECT_THROW(env.step(std::vector<double>(12, 0.0)), std::logic_error);  // no reset yet
  env.reset(5);
  std::mt19937_64 rng(1);
  TimeStep t;
  for (int i = 1; i <= 1000; ++i) {
    env.step(&t, randomAction(&rng).data(), MoveEnv::kActionSize);
    ASSERT_EQ(t.step_index, i);
    ASSERT_EQ(t.discount, 1.0);
    ASSERT_FALSE(t.first);
    ASSERT_GE(t.reward, 0.0);
    ASSERT_LE(t.reward, 1.0);
    if (i < 1000) {
      ASSERT_FALSE(t.last) << "ended early at step " << i << ": " << t.message;
    }
  }
  EXPECT_TRUE(t.last);
  EXPECT_TRUE(t.truncated);
  EXPECT_EQ(t.end_reason, EndReason::kTimeLimit);
  EXPECT_FALSE(env.episodeRunning());
  try {
    env.step(std::vector<double>(12, 0.0));
    FAIL() << "stepped past the end";
  } catch (const std::logic_error& e) {
    expectMessageHas(e, "reset");
  }
  // a new episode starts cleanly
  const TimeStep first = env.reset(6);
  EXPECT_TRUE(first.first);
  EXPECT_EQ(env.step(std::vector<double>(12, 0.0)).step_index, 1);
}

TEST(MoveEnvEpisode, ConfiguredLengthIsHonoured) {
  MoveEnvConfig config;
  config.episode_steps = 3;
  config.physics_steps_per_control = 2;
  MoveEnv env(config);
  env.reset(0);
  const std::vector<double> zero(12, 0.0);
  EXPECT_FALSE(env.step(zero).last);
  EXPECT_NEAR(env.data()->time, 0.01, 1e-12);
  EXPECT_FALSE(env.step(zero).last);
  const TimeStep t = env.step(zero);
  EXPECT_TRUE(t.last);
  EXPECT_TRUE(t.truncated);
}

TEST(MoveEnvEpisode, ANewLengthAppliesFromTheNextEpisode) {
  MoveEnvConfig config;
  config.episode_steps = 4;
  MoveEnv env(config);
  env.reset(0);
  const std::vector<double> zero(12, 0.0);
  env.step(zero);
  env.setEpisodeSteps(2);  // the running episode keeps its 4 steps
  EXPECT_EQ(env.episodeLimit(), 4);
  EXPECT_FALSE(env.step(zero).last);
  EXPECT_FALSE(env.step(zero).last);
  EXPECT_TRUE(env.step(zero).last);
  env.reset(1);  // the next one has 2
  EXPECT_EQ(env.episodeLimit(), 2);
  EXPECT_FALSE(env.step(zero).last);
  const TimeStep t = env.step(zero);
  EXPECT_TRUE(t.last);
  EXPECT_TRUE(t.truncated);
  EXPECT_EQ(env.config().episode_steps, 2);
  EXPECT_THROW(env.setEpisodeSteps(0), std::invalid_argument);
  EXPECT_EQ(env.config().episode_steps, 2);
}

TEST(MoveEnvEpisode, DivergenceEndsTheEpisodeWithoutNaN) {
  MoveEnv env(MoveEnvConfig{});
  env.reset(1);
  // A torso flung at 1e7 m/s: finite, accepted, and the constraint solver blows up within steps.
  PhysicsState s = env.state();
  s.qvel[0] = 1e7;
  env.setState(s);
  const std::vector<double> zero(12, 0.0);
  TimeStep previous = env.observe();
  TimeStep t;
  int steps = 0;
  for (; steps < 20; ++steps) {
    t = env.step(zero);
    for (double x : t.observation) ASSERT_TRUE(std::isfinite(x));
    ASSERT_TRUE(std::isfinite(t.reward));
    if (t.last) break;
    previous = t;
  }
  ASSERT_TRUE(t.last) << "did not diverge";
  EXPECT_FALSE(t.truncated);
  EXPECT_EQ(t.end_reason, EndReason::kDiverged);
  EXPECT_EQ(t.reward, 0.0);
  EXPECT_EQ(t.discount, 1.0);
  EXPECT_NE(t.message.find("diverged"), std::string::npos) << t.message;
  EXPECT_TRUE(sameBits(t.observation, previous.observation)) << "not the last finite observation";
  EXPECT_THROW(env.step(zero), std::logic_error);
  // the environment recovers with a reset
  env.reset(2);
  const TimeStep after = env.step(zero);
  EXPECT_FALSE(after.last);
  EXPECT_EQ(after.end_reason, EndReason::kNone);
}

TEST(MoveEnvState, RefusesBadStatesAndLosesNothing) {
  MoveEnv env(MoveEnvConfig{});
  env.reset(3);
  std::mt19937_64 rng(4);
  for (int i = 0; i < 5; ++i) env.step(randomAction(&rng));
  const PhysicsState before = env.state();

  PhysicsState wrong = before;
  wrong.qpos.pop_back();
  try {
    env.setState(wrong);
    FAIL() << "short qpos accepted";
  } catch (const std::invalid_argument& e) {
    expectMessageHas(e, "qpos");
    expectMessageHas(e, "23");
  }
  PhysicsState nan = before;
  nan.qvel[3] = std::numeric_limits<double>::quiet_NaN();
  try {
    env.setState(nan);
    FAIL() << "NaN qvel accepted";
  } catch (const std::invalid_argument& e) {
    expectMessageHas(e, "qvel[3]");
  }
  // a hinge at 1e9 rad/s: MuJoCo finds the acceleration unusable, the state is refused
  PhysicsState wild = before;
  wild.qvel[6] = 1e9;
  try {
    env.setState(wild);
    FAIL() << "unstable state accepted";
  } catch (const std::invalid_argument& e) {
    expectMessageHas(e, "qacc");
  }
  const PhysicsState after = env.state();
  EXPECT_TRUE(sameBits(before.qpos, after.qpos));
  EXPECT_TRUE(sameBits(before.qvel, after.qvel));
  EXPECT_TRUE(sameBits(before.act, after.act));
  EXPECT_TRUE(sameBits(before.qacc_warmstart, after.qacc_warmstart));
  EXPECT_EQ(before.time, after.time);
  EXPECT_FALSE(env.step(randomAction(&rng)).last);
}

TEST(MoveEnvDeterminism, SameSeedAndActionsGiveIdenticalTrajectories) {
  MoveEnv a(MoveEnvConfig{});
  MoveEnv b(MoveEnvConfig{});
  const TimeStep ta = a.reset(42);
  const TimeStep tb = b.reset(42);
  ASSERT_TRUE(sameBits(ta.observation, tb.observation));
  std::mt19937_64 rng(17);
  for (int i = 0; i < 200; ++i) {
    const std::vector<double> action = randomAction(&rng);
    const TimeStep sa = a.step(action);
    const TimeStep sb = b.step(action);
    ASSERT_TRUE(sameBits(sa.observation, sb.observation)) << "step " << i;
    ASSERT_EQ(std::memcmp(&sa.reward, &sb.reward, sizeof(double)), 0) << "step " << i;
  }
  // resetting the same env with the same seed starts identically too
  EXPECT_TRUE(sameBits(a.reset(42).observation, ta.observation));
}

TEST(MoveEnvDeterminism, RestoredStateContinuesBitIdentically) {
  MoveEnv a(MoveEnvConfig{});
  MoveEnv b(MoveEnvConfig{});
  a.reset(8);
  b.reset(99);
  std::mt19937_64 rng(23);
  for (int i = 0; i < 50; ++i) a.step(randomAction(&rng));
  b.setState(a.state());
  for (int i = 0; i < 50; ++i) {
    const std::vector<double> action = randomAction(&rng);
    const TimeStep sa = a.step(action);
    const TimeStep sb = b.step(action);
    ASSERT_TRUE(sameBits(sa.observation, sb.observation)) << "step " << i;
  }
}

TEST(MoveEnvLoading, FromAnInstalledCopyViaTheEnvironment) {
  const std::string dir = makeTempDir();
  ASSERT_EQ(system(("mkdir -p " + dir + "/models").c_str()), 0);
  copyFile(defaultModelPath(), dir + "/models/quadruped.xml");

  setenv("QUADRUPED_SIM_SHARE_DIR", dir.c_str(), 1);
  EXPECT_EQ(defaultModelPath(), dir + "/models/quadruped.xml");
  // the URDF is not in the copy: the next place that has it wins
  EXPECT_NE(defaultUrdfPath().find("urdf/quadruped.urdf"), std::string::npos);
  EXPECT_EQ(defaultUrdfPath().find(dir), std::string::npos);
  {
    MoveEnv env(MoveEnvConfig{});
    EXPECT_EQ(env.config().model_path, dir + "/models/quadruped.xml");
    env.reset(0);
    EXPECT_FALSE(env.step(std::vector<double>(12, 0.0)).last);
  }
  unsetenv("QUADRUPED_SIM_SHARE_DIR");
  EXPECT_NE(defaultModelPath(), dir + "/models/quadruped.xml");

  // and by explicit path
  MoveEnvConfig config;
  config.model_path = dir + "/models/quadruped.xml";
  MoveEnv env(config);
  EXPECT_EQ(env.model()->nu, 12);
  EXPECT_EQ(system(("rm -rf " + dir).c_str()), 0);
}

TEST(MoveEnvLoading, FromTheSourceTreeByDefault) {
  unsetenv("QUADRUPED_SIM_SHARE_DIR");
  std::ifstream model(defaultModelPath());
  std::ifstream urdf(defaultUrdfPath());
  EXPECT_TRUE(model.good()) << defaultModelPath();
  EXPECT_TRUE(urdf.good()) << defaultUrdfPath();
  MoveEnv env(MoveEnvConfig{});
  EXPECT_EQ(env.config().model_path, defaultModelPath());
}

TEST(MoveEnvLoading, MissingOrInvalidModelsNameThePath) {
  MoveEnvConfig config;
  config.model_path = "/nonexistent/quadruped_sim/models/quadruped.xml";
  try {
    MoveEnv env(config);
    FAIL() << "missing model accepted";
  } catch (const std::runtime_error& e) {
    expectMessageHas(e, config.model_path);
  }

  const std::string dir = makeTempDir();
  config.model_path = dir + "/broken.xml";
  std::ofstream(config.model_path) << "<mujoco><worldbody><body name='a'><geom type='sphere'/></body>\n";
  try {
    MoveEnv env(config);
    FAIL() << "broken XML accepted";
  } catch (const std::runtime_error& e) {
    expectMessageHas(e, config.model_path);
  }

  // valid MuJoCo, but not the quadruped
  config.model_path = dir + "/ball.xml";
  std::ofstream(config.model_path) << "<mujoco><worldbody><body name='torso'><freejoint/>"
                                      "<geom type='sphere' size='0.1'/></body></worldbody></mujoco>\n";
  try {
    MoveEnv env(config);
    FAIL() << "a ball accepted as the quadruped";
  } catch (const std::runtime_error& e) {
    expectMessageHas(e, config.model_path);
    expectMessageHas(e, "hinge");
  }
  EXPECT_EQ(system(("rm -rf " + dir).c_str()), 0);
}

}  // namespace
}  // namespace quadruped_sim
