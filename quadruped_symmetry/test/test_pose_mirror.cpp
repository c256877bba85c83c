#include <gtest/gtest.h>

#include "quadruped_symmetry/link_balls.h"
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

TEST(PoseMirror, TheTwinStandsOffsetBesideTheRobotWhereverTheRobotIs) {
  Eigen::Isometry3d torso = Eigen::Isometry3d::Identity();
  torso.linear() = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.2, 0.9, -0.3).normalized()).toRotationMatrix();
  for (const double y : {-2.0, 0.0, 0.75, 3.5}) {
    torso.translation() = Eigen::Vector3d(0.4, y, 0.3);
    const Eigen::Isometry3d twin = mirrorPose(torso, twinShift(y, 1.5));
    EXPECT_TRUE(twin.translation().isApprox(Eigen::Vector3d(0.4, y + 1.5, 0.3), 1e-12)) << "y " << y;
    // A point of the robot and its image are as far from the plane y = torso y + 0.75, on either side.
    const Eigen::Vector3d b(0.3, -0.4, 0.1), reflect(1, -1, 1);
    const Eigen::Vector3d point = torso * b, image = twin * reflect.cwiseProduct(b);
    EXPECT_NEAR((point.y() + image.y()) / 2.0, y + 0.75, 1e-12);
    EXPECT_NEAR(point.x(), image.x(), 1e-12);
    EXPECT_NEAR(point.z(), image.z(), 1e-12);
  }
}

TEST(PoseMirror, TheTwinMovesOutOnlyAsFarAsTheRobotReachesTowardIt) {
  // Balls of the robot about its torso at y = 0.4: a standing robot reaches 0.6 toward +y.
  std::vector<BoundingBall> robot{{Eigen::Vector3d(0, 0.4, 0.3), 0.35}, {Eigen::Vector3d(0.2, 0.65, 0.1), 0.35}};
  EXPECT_DOUBLE_EQ(twinOffset(1.5, 0.4, robot, 0.1), 1.5);
  // A leg stretched toward the twin: 2 x 1.1 + 0.1 apart at least.
  robot.push_back({Eigen::Vector3d(0.1, 1.3, 0.1), 0.2});
  EXPECT_DOUBLE_EQ(twinOffset(1.5, 0.4, robot, 0.1), 2.3);
  // The twin on the other side measures the reach that way.
  EXPECT_DOUBLE_EQ(twinOffset(-1.5, 0.4, robot, 0.1), -1.5);
  robot.push_back({Eigen::Vector3d(0.1, -0.6, 0.1), 0.1});
  EXPECT_DOUBLE_EQ(twinOffset(-1.5, 0.4, robot, 0.1), -2.3);
  // Whatever the offset, the balls of the robot and of its image do not meet.
  for (const double offset : {0.0, 0.5, 1.5, -1.0}) {
    const double o = twinOffset(offset, 0.4, robot, 0.1);
    for (const BoundingBall& a : robot) {
      for (const BoundingBall& b : robot) {
        const Eigen::Vector3d image(b.centre.x(), twinShift(0.4, o) - b.centre.y(), b.centre.z());
        EXPECT_GE((a.centre - image).norm(), a.radius + b.radius + 0.1 - 1e-12) << "offset " << offset;
      }
    }
  }
}

TEST(LinkBalls, HoldEveryShapeOfALink) {
  const std::string urdf = R"(<robot name="r">
    <link name="base">
      <visual><origin xyz="0 0 0"/><geometry><mesh filename="package://x/unit.stl" scale="0.3 0.27 0.2"/></geometry></visual>
      <visual><origin xyz="0.3 0.4 0"/><geometry><cylinder radius="0.3" length="0.8"/></geometry></visual>
      <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.25"/></geometry></collision>
    </link>
    <link name="box"><collision><origin xyz="0 0 1"/><geometry><box size="2 2 1"/></geometry></collision></link>
    <link name="empty"/>
    <joint name="a" type="fixed"><parent link="base"/><child link="box"/></joint>
    <joint name="b" type="fixed"><parent link="base"/><child link="empty"/></joint>
  </robot>)";
  const std::map<std::string, std::vector<LinkBall>> balls = linkBalls(urdf, "the test's URDF");
  ASSERT_EQ(balls.at("base").size(), 3u);
  EXPECT_DOUBLE_EQ(balls.at("base")[0].radius, 0.3);  // the mesh's largest scale
  EXPECT_TRUE(balls.at("base")[1].centre.isApprox(Eigen::Vector3d(0.3, 0.4, 0)));
  EXPECT_DOUBLE_EQ(balls.at("base")[1].radius, 0.5);  // hypot(0.3, 0.4)
  EXPECT_DOUBLE_EQ(balls.at("base")[2].radius, 0.25);
  ASSERT_EQ(balls.at("box").size(), 1u);
  EXPECT_TRUE(balls.at("box")[0].centre.isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_DOUBLE_EQ(balls.at("box")[0].radius, 1.5);  // half of sqrt(4 + 4 + 1)
  EXPECT_TRUE(balls.at("empty").empty());
  // Every point of a cylinder is in its ball.
  for (const double a : {0.0, 1.0, 2.5}) {
    for (const double h : {-0.4, 0.0, 0.4}) {
      const Eigen::Vector3d point = Eigen::Vector3d(0.3, 0.4, 0) + Eigen::Vector3d(0.3 * std::cos(a), 0.3 * std::sin(a), h);
      EXPECT_LE((point - balls.at("base")[1].centre).norm(), balls.at("base")[1].radius + 1e-12);
    }
  }
  EXPECT_THROW(linkBalls("<robot name='r'>", "a broken URDF"), std::runtime_error);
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
