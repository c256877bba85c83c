#include <gtest/gtest.h>

#include "quadruped_symmetry/pose_mirror.h"
#include "quadruped_symmetry/sagittal_mirror.h"

using namespace quadruped_symmetry;

TEST(PoseMirror, IsTheReflectionOfEveryPointOfTheBody) {
  // A point b of the body is at T b; the mirrored body, whose own geometry is mirror-symmetric,
  // puts the mirror image of b (R b) at R T b: so T' = R T R.
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.4, 0.9, 0.57);
  const Eigen::Isometry3d m = mirrorPose(t, 1.5);
  EXPECT_NEAR(m.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE((m.linear() * m.linear().transpose()).isIdentity(1e-12));
  const Eigen::Vector3d reflect(1, -1, 1);
  for (const Eigen::Vector3d& b : {Eigen::Vector3d(0.3, 0.2, -0.1), Eigen::Vector3d(-0.2, -0.27, 0.05)}) {
    const Eigen::Vector3d world = t * b;
    const Eigen::Vector3d mirrored_world = m * reflect.cwiseProduct(b);
    EXPECT_TRUE(mirrored_world.isApprox(reflect.cwiseProduct(world) + Eigen::Vector3d(0, 1.5, 0), 1e-12));
  }
  // The quaternion rule (w, x, y, z) -> (w, -x, y, -z).
  const Eigen::Quaterniond q(t.linear()), mq(m.linear());
  const Eigen::Quaterniond expected(q.w(), -q.x(), q.y(), -q.z());
  EXPECT_NEAR(std::abs(mq.dot(expected)), 1.0, 1e-12);
  // Twice (without offset) is the identity.
  EXPECT_TRUE(mirrorPose(mirrorPose(t)).isApprox(t, 1e-12));
}

TEST(PoseMirror, JointMapForAnyMessageOrder) {
  SagittalMirror m;
  m.joint_names = {"yaw_left", "yaw_right", "tail"};
  m.joints = SignedPermutation({1, 0, 2}, {-1, -1, 1});
  const SignedPermutation p = m.jointMapFor({"tail", "yaw_right", "yaw_left"});
  EXPECT_EQ(p.perm(), (std::vector<int>{0, 2, 1}));
  EXPECT_EQ(p.sign(), (std::vector<int>{1, -1, -1}));
  EXPECT_THROW(m.jointMapFor({"yaw_left"}), std::invalid_argument);
  EXPECT_THROW(m.jointMapFor({"neck"}), std::invalid_argument);
}
