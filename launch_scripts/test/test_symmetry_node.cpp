// rostest of symmetry_node on its own: this node publishes joint_states and odom -> base_link like
// the sim and compares what symmetry_node makes of them with quadruped_move_mirror's mirror.
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <quadruped_msgs/MirrorMap.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <map>
#include <random>

#include "quadruped_symmetry/move_mirror.h"
#include "quadruped_symmetry/pose_mirror.h"
#include "sim_client.h"

using quadruped_launch_test::spinUntil;
using quadruped_symmetry::SagittalMirror;

namespace {

// The library's mirror of the robot the test's robot_description holds.
const SagittalMirror& expectedMirror() {
  static const SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror();
  return mirror;
}

}  // namespace

TEST(SymmetryNode, MirrorMapIsLatchedAndIsTheLibrarysMap) {
  ros::NodeHandle nh;
  // Subscribing late (after the node published) still gets the map: it is latched.
  ros::Duration(1.0).sleep();
  quadruped_msgs::MirrorMap::ConstPtr map;
  ros::Subscriber sub =
      nh.subscribe<quadruped_msgs::MirrorMap>("mirror_map", 1, [&](const quadruped_msgs::MirrorMap::ConstPtr& m) { map = m; });
  ASSERT_TRUE(spinUntil([&] { return map != nullptr; }, 30.0)) << "no mirror_map";
  const SagittalMirror& e = expectedMirror();
  const quadruped_sim::MoveEnv env(quadruped_sim::MoveEnvConfig{});
  // Sizes of the layout.
  EXPECT_EQ(map->observation_names.size(), env.layout().size());
  EXPECT_EQ(map->observation_perm.size(), env.layout().size());
  EXPECT_EQ(map->observation_sign.size(), env.layout().size());
  EXPECT_EQ(map->action_names.size(), env.actuators().size());
  EXPECT_EQ(map->action_perm.size(), env.actuators().size());
  EXPECT_EQ(map->action_sign.size(), env.actuators().size());
  EXPECT_EQ(map->joint_names.size(), 16u);
  EXPECT_EQ(map->joint_perm.size(), 16u);
  EXPECT_EQ(map->joint_sign.size(), 16u);
  // The library's map, entry by entry.
  EXPECT_EQ(map->observation_names, e.observation_names);
  EXPECT_EQ(map->observation_perm, e.observation.perm());
  EXPECT_EQ(std::vector<int>(map->observation_sign.begin(), map->observation_sign.end()), e.observation.sign());
  EXPECT_EQ(map->action_names, e.action_names);
  EXPECT_EQ(map->action_perm, e.action.perm());
  EXPECT_EQ(std::vector<int>(map->action_sign.begin(), map->action_sign.end()), e.action.sign());
  EXPECT_EQ(map->joint_names, e.joint_names);
  EXPECT_EQ(map->joint_perm, e.joints.perm());
  EXPECT_EQ(std::vector<int>(map->joint_sign.begin(), map->joint_sign.end()), e.joints.sign());
}

TEST(SymmetryNode, MirroredJointStatesAreTheLibrarysMirrorInAnyNameOrder) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  std::map<std::string, sensor_msgs::JointState::ConstPtr> received;  // by header.frame_id, the message's tag
  ros::Subscriber sub = nh.subscribe<sensor_msgs::JointState>(
      "mirrored/joint_states", 50, [&](const sensor_msgs::JointState::ConstPtr& m) { received[m->header.frame_id] = m; });
  ASSERT_TRUE(spinUntil([&] { return pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0; }, 30.0));

  const SagittalMirror& e = expectedMirror();
  std::mt19937 rng(11);
  std::normal_distribution<double> value;
  std::map<std::string, sensor_msgs::JointState> sent;
  for (int k = 0; k < 8; ++k) {
    // Every message a new name order; values random; efforts only on some.
    sensor_msgs::JointState js;
    js.header.frame_id = "message_" + std::to_string(k);
    js.header.stamp = ros::Time(100 + k);
    js.name = e.joint_names;
    std::shuffle(js.name.begin(), js.name.end(), rng);
    for (std::size_t i = 0; i < js.name.size(); ++i) {
      js.position.push_back(value(rng));
      js.velocity.push_back(value(rng));
      if (k % 2 == 0) js.effort.push_back(value(rng));
    }
    sent[js.header.frame_id] = js;
    pub.publish(js);
  }
  // A message the node cannot mirror (a joint without its counterpart) is dropped, not fatal.
  sensor_msgs::JointState bad;
  bad.header.frame_id = "unmirrorable";
  bad.name = {"yaw_front_left"};
  bad.position = {0.5};
  pub.publish(bad);
  ASSERT_TRUE(spinUntil([&] { return received.size() >= sent.size(); }, 10.0)) << received.size() << " of " << sent.size();
  quadruped_launch_test::spinFor(0.5);
  EXPECT_EQ(received.count("unmirrorable"), 0u);

  for (const auto& [tag, in] : sent) {
    ASSERT_EQ(received.count(tag), 1u) << tag;
    const sensor_msgs::JointState& out = *received.at(tag);
    const quadruped_symmetry::SignedPermutation map = e.jointMapFor(in.name);
    EXPECT_EQ(out.name, in.name) << tag;
    EXPECT_EQ(out.header.stamp, in.header.stamp) << tag;
    const auto check = [&](const std::vector<double>& original, const std::vector<double>& mirrored, const char* field) {
      ASSERT_EQ(mirrored.size(), original.size()) << tag << " " << field;
      std::vector<double> expected(original.size());
      if (!original.empty()) map.apply(expected.data(), original.data());
      for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(mirrored[i], expected[i]) << tag << " " << field << " " << in.name[i];
    };
    check(in.position, out.position, "position");
    check(in.velocity, out.velocity, "velocity");
    check(in.effort, out.effort, "effort");
  }
}

TEST(SymmetryNode, MirroredTorsoIsTheReflectionAboutAPlaneBesideTheTorso) {
  ros::NodeHandle pnh("~");
  double offset_y = 0.0;
  ASSERT_TRUE(pnh.getParam("offset_y", offset_y));
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  tf2_ros::TransformBroadcaster broadcaster;
  // A tilted, turned torso away from the x-z plane.
  Eigen::Isometry3d torso = Eigen::Isometry3d::Identity();
  torso.linear() = (Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX())).toRotationMatrix();
  torso.translation() = Eigen::Vector3d(0.3, 0.8, 0.5);
  geometry_msgs::TransformStamped tf = tf2::eigenToTransform(torso);
  tf.header.frame_id = "odom";
  tf.child_frame_id = "base_link";
  // Broadcast (each time a new stamp, as the sim does) until one of them comes back mirrored.
  std::vector<ros::Time> sent;
  ros::Time stamp;
  const bool ok = spinUntil(
      [&] {
        tf.header.stamp = ros::Time::now();
        broadcaster.sendTransform(tf);
        sent.push_back(tf.header.stamp);
        ros::WallDuration(0.05).sleep();
        for (const ros::Time& t : sent) {
          if (buffer.canTransform("odom", "mirrored/base_link", t)) {
            stamp = t;
            return true;
          }
        }
        return false;
      },
      20.0);
  ASSERT_TRUE(ok) << "no odom -> mirrored/base_link at the stamp of an odom -> base_link";
  const Eigen::Isometry3d mirrored = tf2::transformToEigen(buffer.lookupTransform("odom", "mirrored/base_link", stamp));
  // The reflection about the plane y = 0.8 + offset_y / 2: the twin's torso offset_y beside the robot's.
  const Eigen::Isometry3d expected = quadruped_symmetry::mirrorPose(torso, quadruped_symmetry::twinShift(0.8, offset_y));
  EXPECT_LT((mirrored.translation() - expected.translation()).norm(), 1e-9);
  EXPECT_LT((mirrored.linear() - expected.linear()).norm(), 1e-9);
  EXPECT_NEAR(mirrored.translation().x(), 0.3, 1e-9);
  EXPECT_NEAR(mirrored.translation().y(), 0.8 + offset_y, 1e-9);
  EXPECT_NEAR(mirrored.translation().z(), 0.5, 1e-9);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_symmetry_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
