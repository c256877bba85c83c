// Observation and action mirrors built from entry names on the symmetric fixture robot.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <stdexcept>

#include "quadruped_symmetry/sagittal_mirror.h"

using namespace quadruped_symmetry;

namespace {

std::string fixture(const std::string& name) { return std::string(QUADRUPED_SYMMETRY_FIXTURES) + "/" + name; }

struct Fixture {
  RobotJoints robot = loadUrdfFile(fixture("symmetric_robot.urdf"));
  JointMirror joints = deriveJointMirror(robot);
  std::vector<ActuatorDrive> actuators = {
      {"yaw_front_left", {{"yaw_front_left", 1.0}}, -1.0, 1.0},
      {"lift_front_left", {{"pitch_front_left", 0.5}, {"knee_front_left", -0.5}}, -1.0, 1.1},
      {"yaw_front_right", {{"yaw_front_right", 1.0}}, -1.0, 1.0},
      {"lift_front_right", {{"pitch_front_right", 0.5}, {"knee_front_right", -0.5}}, -1.0, 1.1},
      {"tail_roll", {{"tail_roll", 1.0}}, -2.0, 2.0},
      {"slide_left", {{"slide_left", 1.0}}, -0.02, 0.04},
      {"slide_right", {{"slide_right", 1.0}}, -0.04, 0.02},
  };
  std::vector<MirrorEntry> entries() const {
    std::vector<MirrorEntry> e;
    for (const std::string& j : joints.names) e.push_back({"angle/" + j, j, EntryRule::kJointAngle, 0});
    for (const std::string& j : joints.names) e.push_back({"velocity/" + j, j, EntryRule::kJointVelocity, 0});
    for (const ActuatorDrive& a : actuators) e.push_back({"act/" + a.name, a.name, EntryRule::kActuatorActivation, 0});
    for (int c = 0; c < 3; ++c) e.push_back({"velocimeter/" + std::to_string(c), "velocimeter", EntryRule::kPolarComponent, c});
    e.push_back({"upright", "upright", EntryRule::kInvariant, 0});
    for (int c = 0; c < 3; ++c) e.push_back({"gyro/" + std::to_string(c), "gyro", EntryRule::kAxialComponent, c});
    for (const char* leg : {"front_left", "front_right"}) {
      for (int c = 0; c < 3; ++c) {
        e.push_back({std::string("force/") + leg + "/" + std::to_string(c), std::string("toe_force_") + leg,
                     EntryRule::kPolarComponent, c});
      }
    }
    return e;
  }
};

int indexOf(const std::vector<MirrorEntry>& e, const std::string& name) {
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

template <typename F>
void expectInvalid(F f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    for (const std::string& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "'" << p << "' not in: " << e.what();
    }
  }
}

}  // namespace

TEST(ActionMirror, CounterpartsAndSignsFromTheDrivenJoints) {
  const Fixture f;
  const SignedPermutation a = mirrorActuators(f.actuators, f.joints, SideTokens{});
  EXPECT_EQ(a.perm(), (std::vector<int>{2, 3, 0, 1, 4, 6, 5}));
  EXPECT_EQ(a.sign(), (std::vector<int>{-1, 1, -1, 1, -1, -1, -1}));
}

TEST(ActionMirror, MirroredConfigurationMirrorsEveryActuatorLength) {
  // An actuator's length sum_j c_j q_j at the mirrored configuration is the counterpart's length
  // times the sign: what makes a mirrored servo target the right one.
  const Fixture f;
  const SignedPermutation a = mirrorActuators(f.actuators, f.joints, SideTokens{});
  const SignedPermutation jm(f.joints.counterpart, f.joints.sign);
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  std::vector<double> q(f.joints.size()), mq(f.joints.size());
  for (double& x : q) x = n(rng);
  jm.apply(mq.data(), q.data());
  const auto length = [&](const ActuatorDrive& d, const std::vector<double>& at) {
    double l = 0;
    for (const auto& [j, c] : d.joints) l += c * at[f.joints.index(j)];
    return l;
  };
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(length(f.actuators[i], mq), a.sign()[i] * length(f.actuators[a.perm()[i]], q), 1e-12)
        << f.actuators[i].name;
  }
}

TEST(ActionMirror, RefusesActuatorsThatDoNotMirror) {
  const Fixture f;
  const SideTokens t;
  // Tendon coefficients that mirror with different signs per joint.
  auto bad = f.actuators;
  bad[3].joints[1].second = 0.5;
  expectInvalid([&] { mirrorActuators(bad, f.joints, t); }, {"lift_front_left", "knee_front_right: -0.5",
                                                               "lift_front_right", "knee_front_right: 0.5"});
  // Nothing drives the mirror image.
  bad = f.actuators;
  bad[2].joints = {{"pitch_front_right", 1.0}};
  expectInvalid([&] { mirrorActuators(bad, f.joints, t); }, {"yaw_front_left", "yaw_front_right: -1", "no actuator"});
  // Two actuators claim one counterpart.
  bad = f.actuators;
  bad.push_back({"tail_roll_spare", {{"tail_roll", -1.0}}, -2.0, 2.0});
  expectInvalid([&] { mirrorActuators(bad, f.joints, t); }, {"tail_roll", "tail_roll_spare", "both"});
  // Control ranges that do not mirror (the slide's sign is -1: [-0.02, 0.04] -> [-0.04, 0.02]).
  bad = f.actuators;
  bad[6].ctrl_min = -0.02;
  bad[6].ctrl_max = 0.04;
  expectInvalid([&] { mirrorActuators(bad, f.joints, t); }, {"slide_left", "slide_right", "control ranges", "[-0.04, 0.02]"});
  // Names that disagree with the joints.
  bad = f.actuators;
  bad[0].name = "m1_left";
  bad[2].name = "m2_right";
  bad[1].name = "m2_left";
  bad[3].name = "m1_right";
  expectInvalid([&] { mirrorActuators(bad, f.joints, t); }, {"m1_left", "by its joints onto 'm2_right'", "'m1_right'"});
  // A joint the URDF does not have.
  bad = f.actuators;
  bad[4].joints = {{"elbow", 1.0}};
  expectInvalid([&] { mirrorActuators(bad, f.joints, t); }, {"tail_roll", "elbow", "not a movable joint"});
}

TEST(ObservationMirror, EntriesFollowJointsActuatorsAndVectorRules) {
  const Fixture f;
  const std::vector<MirrorEntry> e = f.entries();
  const SagittalMirror m = deriveSagittalMirror(f.robot, e, f.actuators);
  ASSERT_EQ(m.observation.size(), static_cast<int>(e.size()));
  const auto expect = [&](const std::string& entry, const std::string& counterpart, int sign) {
    const int i = indexOf(e, entry);
    ASSERT_GE(i, 0) << entry;
    EXPECT_EQ(e[m.observation.perm()[i]].name, counterpart) << entry;
    EXPECT_EQ(m.observation.sign()[i], sign) << entry;
  };
  expect("angle/yaw_front_left", "angle/yaw_front_right", -1);
  expect("velocity/knee_front_right", "velocity/knee_front_left", 1);
  expect("angle/tail_roll", "angle/tail_roll", -1);
  expect("angle/slide_right", "angle/slide_left", -1);
  expect("act/lift_front_left", "act/lift_front_right", 1);
  expect("act/yaw_front_right", "act/yaw_front_left", -1);
  expect("velocimeter/0", "velocimeter/0", 1);
  expect("velocimeter/1", "velocimeter/1", -1);
  expect("gyro/0", "gyro/0", -1);
  expect("gyro/1", "gyro/1", 1);
  expect("gyro/2", "gyro/2", -1);
  expect("upright", "upright", 1);
  expect("force/front_left/1", "force/front_right/1", -1);
  expect("force/front_right/2", "force/front_left/2", 1);
  // Names and joint order come along; the joint map equals the derived joint mirror.
  EXPECT_EQ(m.observation_names[0], "angle/" + f.joints.names[0]);
  EXPECT_EQ(m.action_names[1], "lift_front_left");
  EXPECT_EQ(m.joint_names, f.joints.names);
  EXPECT_EQ(m.joints.perm(), f.joints.counterpart);
  EXPECT_EQ(m.joints.sign(), f.joints.sign);
  // Applied twice, vectors and batches come back.
  const Eigen::VectorXd x = Eigen::VectorXd::Random(m.observation.size());
  EXPECT_TRUE(m.observation.apply(m.observation.apply(x)).isApprox(x));
  Eigen::MatrixXf batch = Eigen::MatrixXf::Random(m.action.size(), 5), once, twice;
  m.action.applyToColumns(once, batch);
  m.action.applyToColumns(twice, once);
  EXPECT_TRUE(twice.isApprox(batch));
  EXPECT_FALSE(once.isApprox(batch));
}

TEST(ObservationMirror, RefusesEntriesItCannotMirror) {
  const Fixture f;
  const SignedPermutation a = mirrorActuators(f.actuators, f.joints, SideTokens{});
  const auto build = [&](const std::vector<MirrorEntry>& e) { mirrorEntries(e, f.joints, f.actuators, a, SideTokens{}); };
  auto e = f.entries();
  e.push_back({"angle/elbow", "elbow", EntryRule::kJointAngle, 0});
  expectInvalid([&] { build(e); }, {"angle/elbow", "'elbow' is not a movable joint"});
  e = f.entries();
  e.push_back({"act/ghost", "ghost", EntryRule::kActuatorActivation, 0});
  expectInvalid([&] { build(e); }, {"act/ghost", "not an actuator"});
  e = f.entries();
  e.erase(e.begin() + indexOf(e, "gyro/1"));
  expectInvalid([&] { build(e); }, {"gyro", "no component 1"});
  e = f.entries();
  e.erase(e.begin() + indexOf(e, "angle/yaw_front_right"));
  expectInvalid([&] { build(e); }, {"angle/yaw_front_left", "'yaw_front_right' has no angle entry"});
  e = f.entries();
  e.push_back(e[indexOf(e, "upright")]);
  expectInvalid([&] { build(e); }, {"upright", "same scalar"});
  e = f.entries();
  e.push_back({"gyro/3", "gyro", EntryRule::kAxialComponent, 3});
  expectInvalid([&] { build(e); }, {"gyro/3", "component 3", "outside 0..2"});
  e = f.entries();
  e.push_back({"upright/1", "upright", EntryRule::kInvariant, 1});
  expectInvalid([&] { build(e); }, {"upright/1", "must be 0"});
  e = f.entries();
  for (int c = 0; c < 3; ++c) e.push_back({"torque_back_left", "toe_torque_back_left", EntryRule::kAxialComponent, c});
  expectInvalid([&] { build(e); }, {"toe_torque_back_left", "no counterpart", "toe_torque_back_right"});
  // A wrong-size action mirror.
  expectInvalid([&] { mirrorEntries(f.entries(), f.joints, f.actuators, SignedPermutation::identity(2), SideTokens{}); },
                {"size 2", "7 actuators"});
}

TEST(SagittalMirror, JsonHasTheMapAndTheNames) {
  const Fixture f;
  const SagittalMirror m = deriveSagittalMirror(f.robot, f.entries(), f.actuators);
  const std::string json = toJson(m);
  for (const char* key : {"\"observation_perm\": [", "\"observation_sign\": [", "\"action_perm\": [2, 3, 0, 1, 4, 6, 5]",
                          "\"action_sign\": [-1, 1, -1, 1, -1, -1, -1]", "\"observation_names\": [\"angle/",
                          "\"action_names\": [\"yaw_front_left\"", "\"joint_pairs\": [",
                          "{\"joint\": \"tail_roll\", \"counterpart\": \"tail_roll\", \"sign\": -1}"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " not in " << json;
  }
  EXPECT_EQ(m.jointPairs().size(), 7u);  // 4 side pairs and 3 central joints
}
