// rostest of symmetry.launch on the paced sim: the mirrored joint states are the library's mirror
// of the sim's, and the twin drawn under mirrored/ is the mirror image of the robot link by link
// (mirrored/<link> where the reflection, shifted by offset_y, puts the counterpart link).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <map>

#include "quadruped_symmetry/move_mirror.h"
#include "quadruped_symmetry/side_names.h"
#include "sim_client.h"

using quadruped_launch_test::spinUntil;

TEST(SymmetrySim, MirroredJointStatesFollowTheSim) {
  ros::NodeHandle nh;
  const quadruped_symmetry::SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror();
  std::map<ros::Time, sensor_msgs::JointState::ConstPtr> original, mirrored;
  ros::Subscriber a = nh.subscribe<sensor_msgs::JointState>(
      "joint_states", 200, [&](const sensor_msgs::JointState::ConstPtr& m) { original[m->header.stamp] = m; });
  ros::Subscriber b = nh.subscribe<sensor_msgs::JointState>(
      "mirrored/joint_states", 200, [&](const sensor_msgs::JointState::ConstPtr& m) { mirrored[m->header.stamp] = m; });
  // Pairs by stamp: the mirrored message keeps the original's header.
  int pairs = 0;
  ASSERT_TRUE(spinUntil(
      [&] {
        pairs = 0;
        for (const auto& [t, m] : mirrored) pairs += original.count(t);
        return pairs >= 30;
      },
      60.0))
      << pairs << " paired joint states";
  double moved = 0.0;
  for (const auto& [t, out] : mirrored) {
    if (original.count(t) == 0) continue;
    const sensor_msgs::JointState& in = *original.at(t);
    ASSERT_EQ(out->name, in.name);
    ASSERT_EQ(out->position.size(), in.position.size());
    ASSERT_EQ(out->velocity.size(), in.velocity.size());
    ASSERT_EQ(out->effort.size(), in.effort.size());
    const quadruped_symmetry::SignedPermutation map = mirror.jointMapFor(in.name);
    for (std::size_t i = 0; i < in.name.size(); ++i) {
      const int c = map.perm()[i];
      EXPECT_EQ(out->position[i], map.sign()[i] * in.position[c]) << in.name[i];
      EXPECT_EQ(out->velocity[i], map.sign()[i] * in.velocity[c]) << in.name[i];
      if (!in.effort.empty()) EXPECT_EQ(out->effort[i], map.sign()[i] * in.effort[c]) << in.name[i];
      moved = std::max(moved, std::abs(in.velocity[i]));
    }
  }
  // The sim was moving (the robot falls from a random orientation), so the values were not all zero.
  EXPECT_GT(moved, 1e-3);
}

TEST(SymmetrySim, TwinIsTheMirrorImageLinkByLink) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  double offset_y = 0.0;
  ASSERT_TRUE(pnh.getParam("offset_y", offset_y));
  tf2_ros::Buffer buffer(ros::Duration(30.0));
  tf2_ros::TransformListener listener(buffer);
  // A time at which both robots are drawn: a joint state's stamp (the sim's tf and both
  // robot_state_publishers use it).
  ros::Time stamp;
  ros::Subscriber sub = nh.subscribe<sensor_msgs::JointState>(
      "mirrored/joint_states", 10, [&](const sensor_msgs::JointState::ConstPtr& m) { stamp = m->header.stamp; });
  const std::vector<std::string> links = {"hip", "thigh", "knee", "ankle", "toe"};
  const std::vector<std::string> legs = {"front_left", "front_right", "back_right", "back_left"};
  ros::Time t;
  ASSERT_TRUE(spinUntil(
      [&] {
        if (stamp.isZero()) return false;
        t = stamp;
        for (const std::string& leg : legs) {
          if (!buffer.canTransform("world", "mirrored/toe_" + leg, t) || !buffer.canTransform("world", "toe_" + leg, t)) {
            return false;
          }
        }
        return true;
      },
      60.0))
      << "no common time for the robot's and the twin's frames";
  const quadruped_symmetry::SideTokens tokens;
  const Eigen::Matrix3d reflect = Eigen::Vector3d(1, -1, 1).asDiagonal();
  int checked = 0;
  for (const std::string& leg : legs) {
    for (const std::string& link : links) {
      // mirrored/<link>_<leg> is the reflection of <link>_<counterpart leg>.
      const std::string twin = "mirrored/" + link + "_" + leg;
      const std::string source = quadruped_symmetry::swapSide(link + "_" + leg, tokens);
      const Eigen::Isometry3d a = tf2::transformToEigen(buffer.lookupTransform("world", source, t));
      const Eigen::Isometry3d b = tf2::transformToEigen(buffer.lookupTransform("world", twin, t));
      const Eigen::Vector3d expected = reflect * a.translation() + Eigen::Vector3d(0, offset_y, 0);
      EXPECT_LT((b.translation() - expected).norm(), 1e-6) << twin << " vs " << source;
      EXPECT_LT((b.linear() - reflect * a.linear() * reflect).norm(), 1e-6) << twin << " vs " << source;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 20);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_symmetry_sim");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
