// The URDF and the MJCF describe one robot: joints (names, axes in the torso frame, limits), link
// placement at random configurations (MuJoCo's kinematics against forward kinematics of the URDF),
// inertials and total mass; and the left and right legs are mirror images, as the mirror needs.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>

#include "quadruped_sim/move_env.h"

namespace quadruped_sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kTolerance = 1e-6;
const char* kLegs[] = {"front_left", "front_right", "back_right", "back_left"};

Isometry3d toEigen(const urdf::Pose& pose) {
  Isometry3d t = Isometry3d::Identity();
  t.translation() = Vector3d(pose.position.x, pose.position.y, pose.position.z);
  t.linear() = Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).toRotationMatrix();
  return t;
}

Vector3d toEigen(const urdf::Vector3& v) { return Vector3d(v.x, v.y, v.z); }

// The MuJoCo body that carries a URDF link's mass and frame (hip_L's intermediate link has neither:
// the thigh link after the pitch joint is MuJoCo's hip body; the massless root base_link is the
// torso's frame, where the free joint is).
std::string mujocoBodyOf(const std::string& link) {
  if (link.rfind("thigh_", 0) == 0) return "hip_" + link.substr(6);
  if (link == "base_link") return "torso";
  return link;
}

class ModelConsistency : public ::testing::Test {
 protected:
  void SetUp() override {
    char error[1000] = "";
    model_ = mj_loadXML(defaultModelPath().c_str(), nullptr, error, sizeof(error));
    ASSERT_NE(model_, nullptr) << defaultModelPath() << ": " << error;
    data_ = mj_makeData(model_);
    urdf_ = urdf::parseURDFFile(defaultUrdfPath());
    ASSERT_TRUE(urdf_) << "cannot parse " << defaultUrdfPath();
  }
  void TearDown() override {
    if (data_ != nullptr) mj_deleteData(data_);
    if (model_ != nullptr) mj_deleteModel(model_);
  }

  // World poses of all URDF links for a torso pose and joint angles by name.
  std::map<std::string, Isometry3d> urdfForwardKinematics(const Isometry3d& torso,
                                                          const std::map<std::string, double>& angles) const {
    std::map<std::string, Isometry3d> poses;
    const auto visit = [&](const auto& self, const urdf::LinkConstSharedPtr& link, const Isometry3d& pose) -> void {
      poses[link->name] = pose;
      for (const urdf::JointSharedPtr& joint : link->child_joints) {
        Isometry3d child = pose * toEigen(joint->parent_to_joint_origin_transform);
        if (joint->type == urdf::Joint::REVOLUTE) {
          child.rotate(Eigen::AngleAxisd(angles.at(joint->name), toEigen(joint->axis).normalized()));
        }
        self(self, urdf_->getLink(joint->child_link_name), child);
      }
    };
    visit(visit, urdf_->getRoot(), torso);
    return poses;
  }

  // Places MuJoCo's torso and hinges and runs its kinematics.
  void mujocoKinematics(const Isometry3d& torso, const std::map<std::string, double>& angles) {
    mj_resetData(model_, data_);
    const Quaterniond q(torso.linear());
    const Vector3d p = torso.translation();
    double* root = data_->qpos;  // the free joint comes first
    root[0] = p.x();
    root[1] = p.y();
    root[2] = p.z();
    root[3] = q.w();
    root[4] = q.x();
    root[5] = q.y();
    root[6] = q.z();
    for (const auto& entry : angles) {
      const int j = mj_name2id(model_, mjOBJ_JOINT, entry.first.c_str());
      data_->qpos[model_->jnt_qposadr[j]] = entry.second;
    }
    mj_kinematics(model_, data_);
  }

  Vector3d bodyPosition(const std::string& body) const {
    const int b = mj_name2id(model_, mjOBJ_BODY, body.c_str());
    EXPECT_GE(b, 0) << "no MuJoCo body " << body;
    return Vector3d(data_->xpos[3 * b], data_->xpos[3 * b + 1], data_->xpos[3 * b + 2]);
  }

  Matrix3d bodyRotation(const std::string& body) const {
    const int b = mj_name2id(model_, mjOBJ_BODY, body.c_str());
    Matrix3d r;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) r(i, k) = data_->xmat[9 * b + 3 * i + k];
    return r;
  }

  std::map<std::string, double> zeroAngles() const {
    std::map<std::string, double> angles;
    for (int j = 0; j < model_->njnt; ++j) {
      if (model_->jnt_type[j] == mjJNT_HINGE) angles[mj_id2name(model_, mjOBJ_JOINT, j)] = 0.0;
    }
    return angles;
  }

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  urdf::ModelInterfaceSharedPtr urdf_;
};

TEST_F(ModelConsistency, SameJointsAndLimits) {
  std::set<std::string> mujoco_hinges, urdf_revolute;
  for (int j = 0; j < model_->njnt; ++j) {
    if (model_->jnt_type[j] == mjJNT_HINGE) mujoco_hinges.insert(mj_id2name(model_, mjOBJ_JOINT, j));
  }
  for (const auto& entry : urdf_->joints_) {
    if (entry.second->type == urdf::Joint::REVOLUTE) urdf_revolute.insert(entry.first);
  }
  EXPECT_EQ(mujoco_hinges.size(), 16u);
  EXPECT_EQ(mujoco_hinges, urdf_revolute);
  for (const std::string& name : mujoco_hinges) {
    const int j = mj_name2id(model_, mjOBJ_JOINT, name.c_str());
    const urdf::JointConstSharedPtr joint = urdf_->getJoint(name);
    ASSERT_TRUE(joint && joint->limits) << name;
    EXPECT_TRUE(model_->jnt_limited[j]) << name;
    EXPECT_NEAR(joint->limits->lower, model_->jnt_range[2 * j], 1e-12) << name;
    EXPECT_NEAR(joint->limits->upper, model_->jnt_range[2 * j + 1], 1e-12) << name;
    EXPECT_NEAR(joint->dynamics ? joint->dynamics->damping : 0.0, model_->dof_damping[model_->jnt_dofadr[j]], 1e-12)
        << name;
  }
  // every other URDF joint is a fixed toe mount, or the root's fixed joint to the torso
  EXPECT_EQ(urdf_->joints_.size(), 21u);
  ASSERT_TRUE(urdf_->getJoint("base_link_to_torso"));
  EXPECT_EQ(urdf_->getJoint("base_link_to_torso")->type, urdf::Joint::FIXED);
  for (const char* leg : kLegs) {
    const urdf::JointConstSharedPtr mount = urdf_->getJoint(std::string("toe_mount_") + leg);
    ASSERT_TRUE(mount) << leg;
    EXPECT_EQ(mount->type, urdf::Joint::FIXED);
  }
}

TEST_F(ModelConsistency, SameAxesInTheTorsoFrame) {
  // Torso at the world origin, so world = torso frame; zero angles.
  const std::map<std::string, double> angles = zeroAngles();
  mujocoKinematics(Isometry3d::Identity(), angles);
  const auto poses = urdfForwardKinematics(Isometry3d::Identity(), angles);
  for (const auto& entry : angles) {
    const int j = mj_name2id(model_, mjOBJ_JOINT, entry.first.c_str());
    const Vector3d mujoco_axis(data_->xaxis[3 * j], data_->xaxis[3 * j + 1], data_->xaxis[3 * j + 2]);
    const urdf::JointConstSharedPtr joint = urdf_->getJoint(entry.first);
    const Isometry3d frame = poses.at(joint->parent_link_name) * toEigen(joint->parent_to_joint_origin_transform);
    const Vector3d urdf_axis = frame.linear() * toEigen(joint->axis).normalized();
    EXPECT_LT((mujoco_axis - urdf_axis).norm(), 1e-12) << entry.first;
    const Vector3d mujoco_anchor(data_->xanchor[3 * j], data_->xanchor[3 * j + 1], data_->xanchor[3 * j + 2]);
    EXPECT_LT((mujoco_anchor - frame.translation()).norm(), 1e-12) << entry.first;
  }
}

TEST_F(ModelConsistency, LinksAgreeAtRandomConfigurations) {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    // random torso pose and joint angles within the limits
    Isometry3d torso = Isometry3d::Identity();
    torso.translation() = Vector3d(normal(rng), normal(rng), 0.5 + unit(rng));
    torso.linear() = Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized().toRotationMatrix();
    std::map<std::string, double> angles = zeroAngles();
    for (auto& entry : angles) {
      const int j = mj_name2id(model_, mjOBJ_JOINT, entry.first.c_str());
      const double lo = model_->jnt_range[2 * j], hi = model_->jnt_range[2 * j + 1];
      entry.second = lo + (hi - lo) * unit(rng);
    }
    mujocoKinematics(torso, angles);
    const auto poses = urdfForwardKinematics(torso, angles);
    ASSERT_EQ(poses.size(), 22u);
    for (const auto& entry : poses) {
      const std::string& link = entry.first;
      // hip_L (after yaw) sits where MuJoCo's hip body is, turned by yaw only
      const std::string body = link.rfind("hip_", 0) == 0 ? link : mujocoBodyOf(link);
      const double position_error = (bodyPosition(body) - entry.second.translation()).norm();
      worst = std::max(worst, position_error);
      ASSERT_LT(position_error, kTolerance) << link << " trial " << trial;
      if (link.rfind("hip_", 0) != 0) {
        ASSERT_LT((bodyRotation(body) - entry.second.linear()).norm(), kTolerance) << link << " trial " << trial;
      }
    }
  }
  RecordProperty("worst_position_error", std::to_string(worst));
}

TEST_F(ModelConsistency, SameInertialsAndTotalMass) {
  double mujoco_total = 0.0, urdf_total = 0.0;
  for (int b = 1; b < model_->nbody; ++b) mujoco_total += model_->body_mass[b];
  for (const auto& entry : urdf_->links_) {
    const urdf::LinkConstSharedPtr& link = entry.second;
    if (!link->inertial) {
      EXPECT_TRUE(link->name.rfind("hip_", 0) == 0 || link->name == "base_link") << link->name << " has no inertial";
      continue;
    }
    urdf_total += link->inertial->mass;
    const int b = mj_name2id(model_, mjOBJ_BODY, mujocoBodyOf(link->name).c_str());
    ASSERT_GE(b, 0) << link->name;
    EXPECT_NEAR(link->inertial->mass, model_->body_mass[b], 1e-9) << link->name;
    // centre of mass and full inertia tensor in the body frame
    const Isometry3d frame = toEigen(link->inertial->origin);
    const Vector3d com(model_->body_ipos[3 * b], model_->body_ipos[3 * b + 1], model_->body_ipos[3 * b + 2]);
    EXPECT_LT((frame.translation() - com).norm(), 1e-9) << link->name;
    Matrix3d urdf_inertia;
    urdf_inertia << link->inertial->ixx, link->inertial->ixy, link->inertial->ixz, link->inertial->ixy,
        link->inertial->iyy, link->inertial->iyz, link->inertial->ixz, link->inertial->iyz, link->inertial->izz;
    urdf_inertia = frame.linear() * urdf_inertia * frame.linear().transpose();
    const double* iq = model_->body_iquat + 4 * b;
    const Matrix3d principal = Quaterniond(iq[0], iq[1], iq[2], iq[3]).toRotationMatrix();
    const Vector3d diagonal(model_->body_inertia[3 * b], model_->body_inertia[3 * b + 1], model_->body_inertia[3 * b + 2]);
    const Matrix3d mujoco_inertia = principal * diagonal.asDiagonal() * principal.transpose();
    EXPECT_LT((urdf_inertia - mujoco_inertia).norm(), 1e-9) << link->name;
  }
  EXPECT_NEAR(mujoco_total, 107.1, 0.2);
  EXPECT_NEAR(urdf_total, mujoco_total, 1e-9);
  // the torso ellipsoid of density 1000, about 9.8 kg per leg
  EXPECT_NEAR(model_->body_mass[mj_name2id(model_, mjOBJ_BODY, "torso")], 67.86, 0.01);
  EXPECT_NEAR((mujoco_total - 67.86) / 4, 9.8, 0.05);
  EXPECT_EQ(model_->nq, 23);
  EXPECT_EQ(model_->nv, 22);
  EXPECT_EQ(model_->nu, 12);
  EXPECT_EQ(model_->na, 12);
}

TEST_F(ModelConsistency, TheRootIsAMasslessBaseLinkOnTheTorso) {
  // REP 105's base_link as the root, with no inertial: KDL (robot_state_publisher's kdl_parser)
  // warns about every root link that has one. Fixed to the torso at its origin, so the sim's
  // odom -> base_link is the torso's pose.
  const urdf::LinkConstSharedPtr root = urdf_->getRoot();
  ASSERT_TRUE(root);
  EXPECT_EQ(root->name, "base_link");
  EXPECT_FALSE(root->inertial) << "the root link has an inertial (KDL's warning)";
  ASSERT_EQ(root->child_joints.size(), 1u);
  const urdf::JointConstSharedPtr joint = root->child_joints.front();
  EXPECT_EQ(joint->type, urdf::Joint::FIXED);
  EXPECT_EQ(joint->child_link_name, "torso");
  const Isometry3d origin = toEigen(joint->parent_to_joint_origin_transform);
  EXPECT_LT((origin.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-15);
}

TEST_F(ModelConsistency, LeftAndRightLegsAreMirrorImages) {
  // Reflection y -> -y of the torso frame: left joints map onto right ones with axes equal or opposite
  // as axial vectors (a' = -R a), anchors mirrored; checked in both models.
  const Matrix3d reflect = Vector3d(1.0, -1.0, 1.0).asDiagonal();
  const std::map<std::string, double> angles = zeroAngles();
  mujocoKinematics(Isometry3d::Identity(), angles);
  const auto poses = urdfForwardKinematics(Isometry3d::Identity(), angles);
  const auto mirrorName = [](std::string name) {
    const size_t at = name.find("left");
    return at == std::string::npos ? name : name.replace(at, 4, "right");
  };
  int checked = 0;
  for (const auto& entry : angles) {
    if (entry.first.find("left") == std::string::npos) continue;
    const std::string twin = mirrorName(entry.first);
    const int a = mj_name2id(model_, mjOBJ_JOINT, entry.first.c_str());
    const int b = mj_name2id(model_, mjOBJ_JOINT, twin.c_str());
    ASSERT_GE(b, 0) << twin;
    const Vector3d axis_a(data_->xaxis[3 * a], data_->xaxis[3 * a + 1], data_->xaxis[3 * a + 2]);
    const Vector3d axis_b(data_->xaxis[3 * b], data_->xaxis[3 * b + 1], data_->xaxis[3 * b + 2]);
    const Vector3d mirrored = -(reflect * axis_a);
    const bool yaw = entry.first.rfind("yaw_", 0) == 0;
    // yaw flips its sign under the mirror, pitch/knee/ankle keep it (the reference's table)
    EXPECT_LT((mirrored - (yaw ? -1.0 : 1.0) * axis_b).norm(), 1e-12) << entry.first;
    const Vector3d anchor_a(data_->xanchor[3 * a], data_->xanchor[3 * a + 1], data_->xanchor[3 * a + 2]);
    const Vector3d anchor_b(data_->xanchor[3 * b], data_->xanchor[3 * b + 1], data_->xanchor[3 * b + 2]);
    EXPECT_LT((reflect * anchor_a - anchor_b).norm(), 1e-12) << entry.first;
    // the URDF says the same
    const urdf::JointConstSharedPtr ja = urdf_->getJoint(entry.first);
    const urdf::JointConstSharedPtr jb = urdf_->getJoint(twin);
    const Isometry3d fa = poses.at(ja->parent_link_name) * toEigen(ja->parent_to_joint_origin_transform);
    const Isometry3d fb = poses.at(jb->parent_link_name) * toEigen(jb->parent_to_joint_origin_transform);
    EXPECT_LT((-(reflect * (fa.linear() * toEigen(ja->axis))) - (yaw ? -1.0 : 1.0) * (fb.linear() * toEigen(jb->axis))).norm(),
              1e-12)
        << entry.first;
    EXPECT_LT((reflect * fa.translation() - fb.translation()).norm(), 1e-12) << entry.first;
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

TEST_F(ModelConsistency, SameContactShapesAtTheToes) {
  for (const char* leg : kLegs) {
    const int g = mj_name2id(model_, mjOBJ_GEOM, (std::string("toe_") + leg).c_str());
    ASSERT_GE(g, 0) << leg;
    EXPECT_EQ(model_->geom_type[g], mjGEOM_SPHERE);
    EXPECT_DOUBLE_EQ(model_->geom_size[3 * g], 0.08);
    EXPECT_DOUBLE_EQ(model_->geom_friction[3 * g], 1.5);
    const urdf::LinkConstSharedPtr toe = urdf_->getLink(std::string("toe_") + leg);
    ASSERT_TRUE(toe && toe->collision && toe->collision->geometry) << leg;
    ASSERT_EQ(toe->collision->geometry->type, urdf::Geometry::SPHERE);
    EXPECT_DOUBLE_EQ(std::static_pointer_cast<urdf::Sphere>(toe->collision->geometry)->radius, 0.08);
  }
}

}  // namespace
}  // namespace quadruped_sim
