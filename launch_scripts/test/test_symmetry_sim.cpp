// rostest of symmetry.launch on the paced sim: the mirrored joint states are the library's mirror
// of the sim's, the twin drawn under mirrored/ is the mirror image of the robot link by link
// (mirrored/<link> where the reflection about a plane beside the robot's torso puts the counterpart
// link), and over a few starts the twin's torso stands offset_y beside the robot's (further only
// while the robot reaches toward it), the two never meeting.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <quadruped_msgs/Reset.h>

#include <algorithm>
#include <limits>
#include <map>

#include "quadruped_symmetry/link_balls.h"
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
          if (!buffer.canTransform("odom", "mirrored/toe_" + leg, t) || !buffer.canTransform("odom", "toe_" + leg, t)) {
            return false;
          }
        }
        return true;
      },
      60.0))
      << "no common time for the robot's and the twin's frames";
  const quadruped_symmetry::SideTokens tokens;
  const Eigen::Matrix3d reflect = Eigen::Vector3d(1, -1, 1).asDiagonal();
  // The mirror plane lies half the twin's offset beside the robot's torso: y -> 2 y_torso + offset - y.
  const Eigen::Vector3d torso = tf2::transformToEigen(buffer.lookupTransform("odom", "torso", t)).translation();
  const Eigen::Vector3d twin_torso =
      tf2::transformToEigen(buffer.lookupTransform("odom", "mirrored/torso", t)).translation();
  const double offset = twin_torso.y() - torso.y();
  EXPECT_GE(offset, offset_y - 1e-9);
  int checked = 0;
  for (const std::string& leg : legs) {
    for (const std::string& link : links) {
      // mirrored/<link>_<leg> is the reflection of <link>_<counterpart leg>.
      const std::string twin = "mirrored/" + link + "_" + leg;
      const std::string source = quadruped_symmetry::swapSide(link + "_" + leg, tokens);
      const Eigen::Isometry3d a = tf2::transformToEigen(buffer.lookupTransform("odom", source, t));
      const Eigen::Isometry3d b = tf2::transformToEigen(buffer.lookupTransform("odom", twin, t));
      const Eigen::Vector3d expected = reflect * a.translation() + Eigen::Vector3d(0, 2 * torso.y() + offset, 0);
      EXPECT_LT((b.translation() - expected).norm(), 1e-6) << twin << " vs " << source;
      EXPECT_LT((b.linear() - reflect * a.linear() * reflect).norm(), 1e-6) << twin << " vs " << source;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 20);
}

// Over a few starts (seeds 0 and 7, where a twin mirrored about a fixed plane met the robot, and
// others), while the robot falls from its random orientation and settles: the twin's torso at the
// robot's x and z, offset_y beside it, or further while a link of the robot reaches toward it; and
// every shape of the robot clear of every shape of the twin (the balls that hold them).
TEST(SymmetrySim, TheTwinStandsBesideTheRobotAndNeverMeetsIt) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  double offset_y = 0.0;
  ASSERT_TRUE(pnh.getParam("offset_y", offset_y));
  std::string urdf;
  ASSERT_TRUE(nh.getParam("robot_description", urdf));
  const std::map<std::string, std::vector<quadruped_symmetry::LinkBall>> balls =
      quadruped_symmetry::linkBalls(urdf, "robot_description");
  tf2_ros::Buffer buffer(ros::Duration(30.0));
  tf2_ros::TransformListener listener(buffer);
  ros::ServiceClient reset = nh.serviceClient<quadruped_msgs::Reset>("reset");
  ASSERT_TRUE(reset.waitForExistence(ros::Duration(60.0)));
  ros::Time stamp;
  ros::Subscriber sub = nh.subscribe<sensor_msgs::JointState>(
      "mirrored/joint_states", 10, [&](const sensor_msgs::JointState::ConstPtr& m) { stamp = m->header.stamp; });
  const auto drawn = [&](const ros::Time& t) {
    for (const auto& [link, shapes] : balls) {
      if (!buffer.canTransform("odom", link, t) || !buffer.canTransform("odom", "mirrored/" + link, t)) return false;
    }
    return true;
  };
  const auto pose = [&](const std::string& frame, const ros::Time& t) -> Eigen::Isometry3d {
    return tf2::transformToEigen(buffer.lookupTransform("odom", frame, t));
  };
  const auto position = [&](const std::string& frame, const ros::Time& t) -> Eigen::Vector3d {
    return pose(frame, t).translation();
  };
  constexpr int kSamplesPerStart = 6;
  int samples = 0, moved_out = 0;
  double smallest_gap = std::numeric_limits<double>::infinity(), largest_offset = 0.0;
  for (const std::uint64_t seed : {0u, 7u, 3u, 11u, 19u}) {
    quadruped_msgs::Reset call;
    call.request.use_seed = true;
    call.request.seed = seed;
    ASSERT_TRUE(reset.call(call)) << "reset with seed " << seed;
    // A fixed number of fresh samples per start (not a wall-clock window: a loaded machine
    // delivers fewer of them per second), 0.2 s apart as the robot settles.
    ros::Time last;
    for (int k = 0; k < kSamplesPerStart; ++k) {
      ros::Time t;
      if (!spinUntil([&] { return !stamp.isZero() && stamp > last && drawn(stamp) && (t = stamp, true); }, 30.0)) {
        ADD_FAILURE() << "no common time for the robot's and the twin's links after the reset with seed " << seed;
        break;
      }
      last = t;
      const Eigen::Vector3d torso = position("torso", t), twin = position("mirrored/torso", t);
      EXPECT_NEAR(twin.x(), torso.x(), 1e-6) << "seed " << seed;
      EXPECT_NEAR(twin.z(), torso.z(), 1e-6) << "seed " << seed;
      const double offset = twin.y() - torso.y();
      EXPECT_GE(offset, offset_y - 1e-9) << "seed " << seed << ": the twin's torso is " << offset << " m beside the robot's";
      largest_offset = std::max(largest_offset, offset);
      if (offset > offset_y + 1e-9) ++moved_out;
      // The robot's balls all on the near side of the twin's (rviz draws each link's shapes in its
      // frame, the twin's under mirrored/).
      double robot_far = -std::numeric_limits<double>::infinity(), twin_near = std::numeric_limits<double>::infinity();
      for (const auto& [link, shapes] : balls) {
        const Eigen::Isometry3d a = pose(link, t), b = pose("mirrored/" + link, t);
        for (const quadruped_symmetry::LinkBall& ball : shapes) {
          robot_far = std::max(robot_far, (a * ball.centre).y() + ball.radius);
          twin_near = std::min(twin_near, (b * ball.centre).y() - ball.radius);
        }
      }
      smallest_gap = std::min(smallest_gap, twin_near - robot_far);
      EXPECT_GT(twin_near, robot_far) << "seed " << seed << ": the robot and the twin meet";
      ++samples;
      spinUntil([] { return false; }, 0.2);
    }
  }
  std::cout << samples << " samples, twin offset up to " << largest_offset << " m (" << moved_out
            << " moved out), smallest gap " << smallest_gap << " m\n";
  EXPECT_EQ(samples, 5 * kSamplesPerStart);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_symmetry_sim");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
