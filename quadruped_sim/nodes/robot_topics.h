// The robot's state as standard ROS topics, read straight from MuJoCo: joint_states (16 hinges),
// torso_velocity, imu, foot_force/<leg>, odom (ground truth) and the world->torso transform. What rviz, rosbag and
// robot_state_publisher use; the learner reads the bundled step instead.
#pragma once

#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <mujoco/mujoco.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/transform_broadcaster.h>

#include <string>
#include <vector>

namespace quadruped_sim {

struct RobotTopicsConfig {
  std::string world_frame = "world";
  std::string frame_prefix;          // prepended to the robot's frames (torso, toe_<leg>)
  std::string base_body = "torso";   // the MuJoCo body (and URDF root link) carrying the free joint
};

class RobotTopics {
 public:
  // Finds the hinges, the base body and the torso and toe sensors by type in model; throws
  // std::runtime_error naming what the model lacks. Advertises on nh (relative names).
  RobotTopics(ros::NodeHandle& nh, const mjModel* model, const RobotTopicsConfig& config);

  // Publishes every topic for the state in data, stamped stamp.
  void publish(const mjData* data, const ros::Time& stamp);

  const std::vector<std::string>& jointNames() const { return joint_state_.name; }
  const std::vector<std::string>& legNames() const { return legs_; }

 private:
  struct Hinge {
    int qpos;
    int dof;
  };
  struct Foot {
    int force_adr;
    int torque_adr;
  };

  const mjModel* model_;
  RobotTopicsConfig config_;
  int base_body_;
  int velocimeter_adr_;
  int gyro_adr_;
  int accelerometer_adr_;
  std::vector<Hinge> hinges_;
  std::vector<Foot> feet_;
  std::vector<std::string> legs_;

  ros::Publisher joint_state_pub_;
  ros::Publisher velocity_pub_;
  ros::Publisher imu_pub_;
  ros::Publisher odom_pub_;
  std::vector<ros::Publisher> foot_pubs_;
  tf2_ros::TransformBroadcaster tf_;

  // Reused messages: names and frames are set once.
  sensor_msgs::JointState joint_state_;
  geometry_msgs::TwistStamped velocity_;
  sensor_msgs::Imu imu_;
  nav_msgs::Odometry odom_;
  std::vector<geometry_msgs::WrenchStamped> wrenches_;
  geometry_msgs::TransformStamped base_tf_;
};

}  // namespace quadruped_sim
