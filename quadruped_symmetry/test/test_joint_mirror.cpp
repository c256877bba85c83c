// The joint mirror derived from small URDF fixtures: signs, geometry checks, and every refusal.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

#include "quadruped_symmetry/joint_mirror.h"

using namespace quadruped_symmetry;

namespace {

std::string fixture(const std::string& name) { return std::string(QUADRUPED_SYMMETRY_FIXTURES) + "/" + name; }

std::map<std::string, int> signsByName(const JointMirror& m) {
  std::map<std::string, int> s;
  for (int i = 0; i < m.size(); ++i) s[m.names[i]] = m.sign[i];
  return s;
}

// Throws with a message containing every one of `parts`.
template <typename E>
void expectError(const std::string& file, const std::vector<std::string>& parts, const JointMirrorOptions& o = {}) {
  try {
    deriveJointMirrorFromFile(fixture(file), o);
    ADD_FAILURE() << file << ": no error";
  } catch (const E& e) {
    for (const std::string& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << file << ": '" << p << "' not in: " << e.what();
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": wrong exception type: " << e.what();
  }
}

// Forward kinematics from the zero-configuration geometry (product of exponentials): where each
// joint's origin is at configuration q, in the base frame. Independent of how signs are derived.
std::vector<Eigen::Vector3d> jointPositions(const RobotJoints& robot, const JointMirror& mirror,
                                            const std::vector<double>& q) {
  std::vector<Eigen::Vector3d> out;
  for (const JointGeometry& g : robot.joints) {
    Eigen::Vector3d x = g.origin;
    // Ancestors' motions, the nearest first (the root's is applied last).
    for (int k = g.parent_joint; k >= 0; k = robot.joints[k].parent_joint) {
      const JointGeometry& a = robot.joints[k];
      if (a.type == JointType::kFixed) continue;
      const double qk = q[mirror.index(a.name)];
      if (a.type == JointType::kPrismatic) {
        x += qk * a.axis;
      } else {
        x = a.origin + Eigen::AngleAxisd(qk, a.axis) * (x - a.origin);
      }
    }
    out.push_back(x);
  }
  return out;
}

}  // namespace

TEST(JointMirror, SignsFollowTheAxesOfTheFixture) {
  const JointMirror m = deriveJointMirrorFromFile(fixture("symmetric_robot.urdf"));
  const std::map<std::string, int> s = signsByName(m);
  // Yaw (z) flips, pitch and knee (y, rotated by +-45 deg) keep, the tail pitch (y) keeps, the
  // tail roll (x) flips, a slide along z keeps, slides along y flip (polar axis).
  EXPECT_EQ(s.at("yaw_front_left"), -1);
  EXPECT_EQ(s.at("yaw_front_right"), -1);
  EXPECT_EQ(s.at("pitch_front_left"), 1);
  EXPECT_EQ(s.at("knee_front_right"), 1);
  EXPECT_EQ(s.at("tail_pitch"), 1);
  EXPECT_EQ(s.at("tail_roll"), -1);
  EXPECT_EQ(s.at("neck_lift"), 1);
  EXPECT_EQ(s.at("slide_left"), -1);
  EXPECT_EQ(s.size(), 11u);  // fixed eye mounts are checked but carry no coordinate
  EXPECT_EQ(m.names[m.counterpart[m.index("knee_front_left")]], "knee_front_right");
  EXPECT_EQ(m.names[m.counterpart[m.index("tail_roll")]], "tail_roll");
  EXPECT_TRUE(SignedPermutation(m.counterpart, m.sign).isInvolution());
}

TEST(JointMirror, MirroredConfigurationPlacesEveryJointAtTheMirrorImage) {
  // The real test of the signs: at random configurations, q' = mirror(q) must put each joint's
  // counterpart where the reflection puts the joint.
  const RobotJoints robot = loadUrdfFile(fixture("symmetric_robot.urdf"));
  const JointMirror m = deriveJointMirror(robot);
  const SignedPermutation map(m.counterpart, m.sign);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < robot.joints.size(); ++i) index[robot.joints[i].name] = static_cast<int>(i);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q(m.size());
    for (double& x : q) x = angle(rng);
    std::vector<double> mq(m.size());
    map.apply(mq.data(), q.data());
    const std::vector<Eigen::Vector3d> p = jointPositions(robot, m, q);
    const std::vector<Eigen::Vector3d> mp = jointPositions(robot, m, mq);
    for (std::size_t i = 0; i < robot.joints.size(); ++i) {
      const std::string& name = robot.joints[i].name;
      const std::string other = name == "eye_left_mount" ? "eye_right_mount"
                                : name == "eye_right_mount" ? "eye_left_mount"
                                : m.names[m.counterpart[m.index(name)]];
      const Eigen::Vector3d reflected(p[i].x(), -p[i].y(), p[i].z());
      EXPECT_LT((mp[index.at(other)] - reflected).norm(), 1e-12) << name << " trial " << trial;
    }
  }
  // A wrong sign breaks it: flipping the pitch's sign misplaces the knees.
  std::vector<int> wrong = m.sign;
  wrong[m.index("pitch_front_left")] = -1;
  wrong[m.index("pitch_front_right")] = -1;
  std::vector<double> q(m.size(), 0.4), mq(m.size());
  SignedPermutation(m.counterpart, wrong).apply(mq.data(), q.data());
  const auto p = jointPositions(robot, m, q);
  const auto mp = jointPositions(robot, m, mq);
  const Eigen::Vector3d knee = p[index.at("knee_front_left")];
  EXPECT_GT((mp[index.at("knee_front_right")] - Eigen::Vector3d(knee.x(), -knee.y(), knee.z())).norm(), 0.05);
}

TEST(JointMirror, OppositeAxisGivesSignMinusOne) {
  const JointMirror m = deriveJointMirrorFromFile(fixture("flipped_axis.urdf"));
  EXPECT_EQ(signsByName(m).at("pitch_left"), -1);
  EXPECT_EQ(signsByName(m).at("pitch_right"), -1);
}

TEST(JointMirror, PermutationForAnyJointOrder) {
  const JointMirror m = deriveJointMirrorFromFile(fixture("flipped_axis.urdf"));
  const SignedPermutation p = m.permutationFor({"pitch_right", "pitch_left"});
  EXPECT_EQ(p.perm(), (std::vector<int>{1, 0}));
  EXPECT_EQ(p.sign(), (std::vector<int>{-1, -1}));
  EXPECT_THROW(m.permutationFor({"pitch_right"}), std::invalid_argument);           // counterpart missing
  EXPECT_THROW(m.permutationFor({"pitch_right", "elbow"}), std::invalid_argument);  // unknown joint
}

TEST(JointMirror, RefusesFilesThatAreNotUrdf) {
  expectError<std::runtime_error>("does_not_exist.urdf", {"does_not_exist.urdf", "missing"});
  expectError<std::runtime_error>("malformed.urdf", {"malformed.urdf", "malformed XML", "line"});
  expectError<std::runtime_error>("not_a_robot.urdf", {"not_a_robot.urdf", "<sdf>", "not <robot>"});
  expectError<std::runtime_error>("invalid_robot.urdf", {"invalid_robot.urdf", "not a valid URDF", "nowhere"});
  EXPECT_THROW(deriveJointMirror(loadUrdfString("", "", "empty parameter")), std::runtime_error);
  // Joints that are not a tree are refused before urdfdom links them into a cycle (and leaks it).
  expectError<std::runtime_error>("joint_loop.urdf", {"joint_loop.urdf", "loop", "thigh_left"});
  expectError<std::runtime_error>("two_parents.urdf", {"two_parents.urdf", "thigh_left", "hip_left", "hip_right", "line"});
}

TEST(JointMirror, RefusesAsymmetricRobots) {
  expectError<std::invalid_argument>("unpaired_side.urdf", {"pitch_left", "no counterpart", "pitch_right"});
  expectError<std::invalid_argument>("double_claim.urdf", {"pitch_left", "PITCH_LEFT", "pitch_right"});
  expectError<std::invalid_argument>("asymmetric_origin.urdf",
                                     {"pitch_left", "pitch_right", "asymmetric origins", "-0.21", "-0.2"});
  expectError<std::invalid_argument>("asymmetric_limits.urdf",
                                     {"pitch_left", "pitch_right", "asymmetric limits", "[-0.5, 1]", "[-1, 0.5]"});
  expectError<std::invalid_argument>("skew_axis.urdf", {"pitch_left", "pitch_right", "(0, 1, 0)", "(0.6, 0.8, 0)"});
  expectError<std::invalid_argument>("central_off_plane.urdf", {"tail_pitch", "no side token", "0.1"});
  expectError<std::invalid_argument>("central_bad_axis.urdf", {"tail_twist", "(-0.6, 0.8, 0)", "neither"});
  expectError<std::invalid_argument>("asymmetric_tree.urdf", {"knee_left", "knee_right", "parents", "hip_left"});
  expectError<std::invalid_argument>("type_mismatch.urdf", {"hip_left", "hip_right", "continuous", "prismatic"});
  expectError<std::invalid_argument>("overflowing_origin.urdf", {"overflowing_origin.urdf", "knee_left", "non-finite"});
}

TEST(JointMirror, FloatingBaseNeedsTheBaseLink) {
  expectError<std::invalid_argument>("floating_base.urdf", {"world_to_torso", "floating", "base_link"});
  JointMirrorOptions o;
  o.base_link = "torso";
  const JointMirror m = deriveJointMirrorFromFile(fixture("floating_base.urdf"), o);
  EXPECT_EQ(m.size(), 2);
  EXPECT_EQ(signsByName(m).at("hip_left"), -1);
  o.base_link = "pelvis";
  expectError<std::invalid_argument>("floating_base.urdf", {"pelvis", "not a link"}, o);
}

TEST(JointMirror, ToleranceIsAnOption) {
  // The 1 cm asymmetry passes a 2 cm tolerance; a negative tolerance is refused by name.
  JointMirrorOptions o;
  o.position_tolerance = 0.02;
  EXPECT_NO_THROW(deriveJointMirrorFromFile(fixture("asymmetric_origin.urdf"), o));
  o.position_tolerance = -1;
  expectError<std::invalid_argument>("asymmetric_origin.urdf", {"position_tolerance"}, o);
}

TEST(JointMirror, ParsesXmlStringsLikeFiles) {
  std::ifstream in(fixture("symmetric_robot.urdf"));
  std::stringstream text;
  text << in.rdbuf();
  const RobotJoints robot = loadUrdfString(text.str(), "", "robot_description");
  EXPECT_EQ(robot.robot_name, "symmetric_robot");
  EXPECT_EQ(robot.base_link, "torso");
  EXPECT_EQ(deriveJointMirror(robot).size(), 11);
  try {
    loadUrdfString("<robot name='x'><link name='a'>", "", "robot_description");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("robot_description"), std::string::npos) << e.what();
  }
}
