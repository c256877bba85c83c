// The robot's state as standard ROS topics, read straight from MuJoCo: joint_states (16 hinges),
// torso_velocity, imu, foot_force/<leg>, odom (ground truth) and the odom -> base_link transform
// (REP 105; base_link is the URDF's massless root, fixed to the torso). What rviz, rosbag and
// robot_state_publisher use; the learner reads the bundled step instead. While frozen (a paused sim
// whose clock stands still) a node that subscribes to tf or joint_states gets the last state at once
// (tf: odom -> base_link and, from the URDF, every moving joint, which robot_state_publisher does not
// send again for an unchanged stamp; it sends the fixed joints on /tf_static, latched); the others
// get nothing repeated (tf refuses a repeated stamp with a warning).
#pragma once

#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <mujoco/mujoco.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>

#include <memory>
#include <string>
#include <vector>

#include "quadruped_sim/joint_frames.h"

namespace quadruped_sim {

struct RobotTopicsConfig {
  std::string world_frame = "odom";  // the fixed frame: REP 105's odom (ground truth, it never drifts)
  std::string frame_prefix;          // prepended to the robot's frames (base_link, toe_<leg>)
  std::string base_frame = "base_link";  // the URDF's root link, where base_body is: the child of odom
  std::string base_body = "torso";   // the MuJoCo body carrying the free joint
  std::string urdf;                  // the robot's URDF (its moving joints for a frozen tf); empty: none
  std::string urdf_source;           // where urdf came from, for messages
};

class RobotTopics {
 public:
  // Finds the hinges, the base body and the torso and toe sensors by type in model; throws
  // std::runtime_error naming what the model lacks. Advertises on nh (relative names).
  RobotTopics(ros::NodeHandle& nh, const mjModel* model, const RobotTopicsConfig& config);

  // Publishes every topic for the state in data, stamped stamp.
  void publish(const mjData* data, const ros::Time& stamp);

  // Frozen: a new subscriber of tf or joint_states gets the last published state (stamp unchanged).
  void setFrozen(bool frozen) { frozen_ = frozen; }
  bool frozen() const { return frozen_; }
  // The last published state as one tf message: odom -> base_link and every moving joint of the
  // URDF (prefixed frames, the last stamp); odom -> base_link only without a URDF. Empty before any
  // publish().
  tf2_msgs::TFMessage frozenTree() const;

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
  ros::Publisher tf_pub_;
  std::unique_ptr<JointFrames> joint_frames_;  // from config.urdf; null without one
  bool frozen_ = false;
  bool published_ = false;

  // Reused messages: names and frames are set once.
  sensor_msgs::JointState joint_state_;
  geometry_msgs::TwistStamped velocity_;
  sensor_msgs::Imu imu_;
  nav_msgs::Odometry odom_;
  std::vector<geometry_msgs::WrenchStamped> wrenches_;
  geometry_msgs::TransformStamped base_tf_;
};

}  // namespace quadruped_sim
