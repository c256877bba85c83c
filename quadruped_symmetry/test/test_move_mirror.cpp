// The derived mirror of the project's robot (quadruped_sim's URDF and Move layout) against the
// rule the reference states in words: legs swap front_left <-> front_right and back_left <->
// back_right; yaw angles, velocities, actions and activations flip; pitch, knee, ankle, lift and
// extend keep their sign; polar vectors flip y, axial vectors flip x and z, upright stays.
#include <gtest/gtest.h>

#include <random>

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "quadruped_symmetry/move_mirror.h"

using namespace quadruped_symmetry;
using quadruped_sim::EntryKind;

namespace {

// The reference's leg pairs, written out here rather than derived from side tokens.
std::string swapLeg(const std::string& name) {
  static const std::vector<std::pair<std::string, std::string>> kLegs = {{"front_left", "front_right"},
                                                                         {"front_right", "front_left"},
                                                                         {"back_left", "back_right"},
                                                                         {"back_right", "back_left"}};
  for (const auto& [from, to] : kLegs) {
    const std::string suffix = "_" + from;
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return name.substr(0, name.size() - suffix.size()) + "_" + to;
    }
  }
  return name;
}

// The reference's sign of a joint or actuator, from the first word of its name.
int referenceSign(const std::string& name) {
  const std::string word = name.substr(0, name.find('_'));
  if (word == "yaw") return -1;
  if (word == "pitch" || word == "knee" || word == "ankle" || word == "lift" || word == "extend") return 1;
  ADD_FAILURE() << "no reference sign for '" << name << "'";
  return 0;
}

int referenceSign(const quadruped_sim::LayoutEntry& e) {
  switch (e.kind) {
    case EntryKind::kAngle:
    case EntryKind::kVelocity:
    case EntryKind::kActivation: return referenceSign(e.source);
    case EntryKind::kPolarVector: return e.component == 1 ? -1 : 1;
    case EntryKind::kAxialVector: return e.component == 1 ? 1 : -1;
    case EntryKind::kScalar: return 1;
  }
  return 0;
}

class MoveMirror : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    env_ = new quadruped_sim::MoveEnv(quadruped_sim::MoveEnvConfig{});
    mirror_ = new SagittalMirror(deriveMoveMirror(*env_));
  }
  static void TearDownTestSuite() {
    delete mirror_;
    delete env_;
  }
  static quadruped_sim::MoveEnv* env_;
  static SagittalMirror* mirror_;
};
quadruped_sim::MoveEnv* MoveMirror::env_ = nullptr;
SagittalMirror* MoveMirror::mirror_ = nullptr;

}  // namespace

TEST_F(MoveMirror, SizesMatchTheLayout) {
  EXPECT_EQ(mirror_->observation.size(), quadruped_sim::MoveEnv::kObservationSize);
  EXPECT_EQ(static_cast<int>(env_->layout().size()), quadruped_sim::MoveEnv::kObservationSize);
  EXPECT_EQ(mirror_->action.size(), quadruped_sim::MoveEnv::kActionSize);
  EXPECT_EQ(mirror_->joints.size(), 16);
  EXPECT_EQ(mirror_->observation_names.size(), env_->layout().size());
  EXPECT_EQ(mirror_->observation_names[47], "torso_upright/torso/scalar/0");
  EXPECT_TRUE(mirror_->observation.isInvolution());
  EXPECT_TRUE(mirror_->action.isInvolution());
}

TEST_F(MoveMirror, ObservationMirrorIsTheReferenceRule) {
  const quadruped_sim::ObservationLayout& layout = env_->layout();
  int flipped = 0;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const quadruped_sim::LayoutEntry& e = layout[i];
    // The counterpart: same kind and component, the leg swapped.
    int expected = -1;
    for (std::size_t k = 0; k < layout.size(); ++k) {
      if (layout[k].kind == e.kind && layout[k].component == e.component && layout[k].source == swapLeg(e.source)) {
        expected = static_cast<int>(k);
      }
    }
    ASSERT_GE(expected, 0) << mirror_->observation_names[i];
    EXPECT_EQ(mirror_->observation.perm()[i], expected) << mirror_->observation_names[i];
    EXPECT_EQ(mirror_->observation.sign()[i], referenceSign(e)) << mirror_->observation_names[i];
    flipped += mirror_->observation.sign()[i] < 0;
  }
  // 4 yaw angles + 4 yaw velocities + 4 yaw activations + velocimeter y + accelerometer y + gyro x, z
  // + 4 toe force y + 4 x 2 toe torque x, z.
  EXPECT_EQ(flipped, 12 + 1 + 1 + 2 + 4 + 8);
}

TEST_F(MoveMirror, ActionAndJointMirrorsAreTheReferenceRule) {
  for (int i = 0; i < mirror_->action.size(); ++i) {
    const std::string& name = mirror_->action_names[i];
    EXPECT_EQ(name, env_->actuators()[i].name);
    EXPECT_EQ(mirror_->action_names[mirror_->action.perm()[i]], swapLeg(name)) << name;
    EXPECT_EQ(mirror_->action.sign()[i], referenceSign(name)) << name;
  }
  for (int i = 0; i < mirror_->joints.size(); ++i) {
    const std::string& name = mirror_->joint_names[i];
    EXPECT_EQ(mirror_->joint_names[mirror_->joints.perm()[i]], swapLeg(name)) << name;
    EXPECT_EQ(mirror_->joints.sign()[i], referenceSign(name)) << name;
  }
}

TEST_F(MoveMirror, CanonicalActionsCommuteWithTheMirror) {
  // The learner mirrors actions in the canonical space: the controls of M_a a must be the mirror of
  // the controls of a, for every actuator (a sign-flipped one needs a range symmetric to its
  // partner's, which deriveMoveMirror checks).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1.5, 1.5);
  const std::vector<quadruped_sim::ActuatorInfo>& actuators = env_->actuators();
  const int n = static_cast<int>(actuators.size());
  auto controls = [&](const Eigen::VectorXd& a) {
    Eigen::VectorXd c(n);
    for (int i = 0; i < n; ++i) {
      c(i) = quadruped_sim::actionToControl(quadruped_sim::ActionSpace::kCanonical, a(i), actuators[i].ctrl_min,
                                            actuators[i].ctrl_max);
    }
    return c;
  };
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd a(n);
    for (int i = 0; i < n; ++i) a(i) = uniform(rng);
    const Eigen::VectorXd mirrored_then_mapped = controls(mirror_->action.apply(a));
    const Eigen::VectorXd mapped_then_mirrored = mirror_->action.apply(controls(a));
    EXPECT_LT((mirrored_then_mapped - mapped_then_mirrored).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
  }
}

TEST_F(MoveMirror, UrdfStringGivesTheSameMapAndBadInputIsNamed) {
  std::ifstream in(quadruped_sim::defaultUrdfPath());
  std::stringstream text;
  text << in.rdbuf();
  const SagittalMirror from_string = deriveMoveMirrorFromUrdfString(*env_, text.str());
  EXPECT_EQ(from_string.observation.perm(), mirror_->observation.perm());
  EXPECT_EQ(from_string.observation.sign(), mirror_->observation.sign());
  EXPECT_EQ(from_string.action.sign(), mirror_->action.sign());
  try {
    deriveMoveMirror(*env_, "/nonexistent/quadruped.urdf");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/quadruped.urdf"), std::string::npos) << e.what();
  }
  // A URDF that lacks the layout's joints: the layout entry is named.
  try {
    deriveMoveMirrorFromUrdfString(*env_, "<robot name='r'><link name='torso'/></robot>");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("yaw_front_left"), std::string::npos) << e.what();
  }
}

TEST_F(MoveMirror, StateMirrorReflectsTheFreeJointAndFollowsTheJoints) {
  const PhysicsStateMirror s(env_->model(), *mirror_);
  const mjModel* m = env_->model();
  EXPECT_EQ(s.qpos().size(), m->nq);
  EXPECT_EQ(s.qvel().size(), m->nv);
  EXPECT_EQ(s.act().size(), m->na);
  quadruped_sim::PhysicsState in = env_->state();
  for (std::size_t i = 0; i < in.qpos.size(); ++i) in.qpos[i] = 0.1 * (i + 1);
  for (std::size_t i = 0; i < in.qvel.size(); ++i) in.qvel[i] = -0.2 * (i + 1);
  for (std::size_t i = 0; i < in.act.size(); ++i) in.act[i] = 0.01 * (i + 1);
  const quadruped_sim::PhysicsState out = s.apply(in);
  // Free joint (qpos 0..6, qvel 0..5).
  EXPECT_EQ(std::vector<double>(out.qpos.begin(), out.qpos.begin() + 7),
            (std::vector<double>{in.qpos[0], -in.qpos[1], in.qpos[2], in.qpos[3], -in.qpos[4], in.qpos[5], -in.qpos[6]}));
  EXPECT_EQ(std::vector<double>(out.qvel.begin(), out.qvel.begin() + 6),
            (std::vector<double>{in.qvel[0], -in.qvel[1], in.qvel[2], -in.qvel[3], in.qvel[4], -in.qvel[5]}));
  // A yaw and a knee.
  const auto qadr = [&](const char* j) { return m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, j)]; };
  EXPECT_EQ(out.qpos[qadr("yaw_front_left")], -in.qpos[qadr("yaw_front_right")]);
  EXPECT_EQ(out.qpos[qadr("knee_back_right")], in.qpos[qadr("knee_back_left")]);
  const int yaw_fl = mj_name2id(m, mjOBJ_ACTUATOR, "yaw_front_left") - (m->nu - m->na);
  const int yaw_fr = mj_name2id(m, mjOBJ_ACTUATOR, "yaw_front_right") - (m->nu - m->na);
  EXPECT_EQ(out.act[yaw_fl], -in.act[yaw_fr]);
  const quadruped_sim::PhysicsState twice = s.apply(out);
  EXPECT_EQ(twice.qpos, in.qpos);
  EXPECT_EQ(twice.qvel, in.qvel);
  EXPECT_EQ(twice.act, in.act);
}
