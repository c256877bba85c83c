// JointFrames against MuJoCo's own kinematics: the URDF's moving joints, composed from the torso
// at random joint angles, place every link with a MuJoCo body where MuJoCo puts that body.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "quadruped_sim/joint_frames.h"
#include "quadruped_sim/move_env.h"

namespace quadruped_sim {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The MuJoCo body of a URDF link (the thigh link after the pitch joint is MuJoCo's hip body; the
// hip link between the yaw and pitch joints has none).
std::string mujocoBodyOf(const std::string& link) {
  if (link.rfind("thigh_", 0) == 0) return "hip_" + link.substr(6);
  if (link.rfind("hip_", 0) == 0) return "";
  return link;
}

TEST(JointFrames, PlaceTheLinksWhereMuJoCoPutsItsBodies) {
  char error[1000] = "";
  mjModel* model = mj_loadXML(defaultModelPath().c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(model, nullptr) << error;
  mjData* data = mj_makeData(model);
  const JointFrames frames(readText(defaultUrdfPath()), defaultUrdfPath());
  EXPECT_EQ(frames.size(), 16u);  // four hinges per leg

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-0.8, 0.8);
  int compared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    mj_resetData(model, data);
    data->qpos[0] = 0.3;
    data->qpos[1] = -0.2;
    data->qpos[2] = 0.5;
    const Eigen::Quaterniond torso_rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(0.3, 0.5, 0.8).normalized()));
    data->qpos[3] = torso_rotation.w();
    data->qpos[4] = torso_rotation.x();
    data->qpos[5] = torso_rotation.y();
    data->qpos[6] = torso_rotation.z();
    std::map<std::string, double> angles;
    for (int j = 0; j < model->njnt; ++j) {
      if (model->jnt_type[j] != mjJNT_HINGE) continue;
      const double q = angle(rng);
      data->qpos[model->jnt_qposadr[j]] = q;
      angles[mj_id2name(model, mjOBJ_JOINT, j)] = q;
    }
    mj_kinematics(model, data);

    // World poses of the links: the torso's, then each joint's transform after its parent's.
    std::map<std::string, Eigen::Isometry3d> world;
    world["torso"] = Eigen::Isometry3d::Identity();
    world["torso"].translation() = Eigen::Vector3d(data->qpos[0], data->qpos[1], data->qpos[2]);
    world["torso"].linear() = torso_rotation.toRotationMatrix();
    const std::vector<JointFrames::Frame> tree = frames.at(angles);
    for (std::size_t pass = 0; pass < tree.size(); ++pass) {
      for (const JointFrames::Frame& f : tree) {
        if (world.count(f.parent) && !world.count(f.child)) world[f.child] = world[f.parent] * f.transform;
      }
    }
    for (const JointFrames::Frame& f : tree) {
      ASSERT_TRUE(world.count(f.child)) << f.child << " is not below the torso";
      const std::string body = mujocoBodyOf(f.child);
      if (body.empty()) continue;
      const int b = mj_name2id(model, mjOBJ_BODY, body.c_str());
      ASSERT_GE(b, 0) << "no MuJoCo body " << body;
      const Eigen::Vector3d position(data->xpos[3 * b], data->xpos[3 * b + 1], data->xpos[3 * b + 2]);
      Eigen::Matrix3d rotation;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) rotation(i, k) = data->xmat[9 * b + 3 * i + k];
      EXPECT_LT((world[f.child].translation() - position).norm(), 1e-9) << f.child << " trial " << trial;
      EXPECT_LT((world[f.child].linear() - rotation).norm(), 1e-9) << f.child << " trial " << trial;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 20 * 12);  // thigh, knee and ankle of four legs
  mj_deleteData(data);
  mj_deleteModel(model);
}

TEST(JointFrames, AMissingAngleIsZeroAndABadUrdfIsNamed) {
  const JointFrames frames(readText(defaultUrdfPath()), defaultUrdfPath());
  const std::vector<JointFrames::Frame> zero = frames.at({});
  const std::vector<JointFrames::Frame> bent = frames.at({{"knee_front_left", 0.5}});
  ASSERT_EQ(zero.size(), bent.size());
  for (std::size_t i = 0; i < zero.size(); ++i) {
    const bool moved = !zero[i].transform.isApprox(bent[i].transform);
    EXPECT_EQ(moved, zero[i].joint == "knee_front_left") << zero[i].joint;
  }
  try {
    JointFrames bad("<robot name='x'><link name='a'/><joint name='j' type='revolute'>", "parameter robot_description");
    FAIL() << "a broken URDF was parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameter robot_description"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quadruped_sim
