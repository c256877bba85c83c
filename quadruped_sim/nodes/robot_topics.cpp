#include "robot_topics.h"

#include <tf2_eigen/tf2_eigen.h>

#include <map>
#include <stdexcept>

namespace quadruped_sim {
namespace {

// The sensordata address of the first sensor of type on a site, or -1.
int sensorAddress(const mjModel* m, int type, int site = -1) {
  for (int i = 0; i < m->nsensor; ++i) {
    if (m->sensor_type[i] != type) continue;
    if (site >= 0 && !(m->sensor_objtype[i] == mjOBJ_SITE && m->sensor_objid[i] == site)) continue;
    return m->sensor_adr[i];
  }
  return -1;
}

int requireSensor(const mjModel* m, int type, const char* what) {
  const int adr = sensorAddress(m, type);
  if (adr < 0) throw std::runtime_error(std::string("RobotTopics: the model has no ") + what + " sensor");
  return adr;
}

}  // namespace

RobotTopics::RobotTopics(ros::NodeHandle& nh, const mjModel* model, const RobotTopicsConfig& config)
    : model_(model), config_(config) {
  // The base body carries the free joint; its pose is the odom -> base_link transform.
  base_body_ = mj_name2id(model, mjOBJ_BODY, config.base_body.c_str());
  if (base_body_ < 0) throw std::runtime_error("RobotTopics: the model has no body '" + config.base_body + "'");
  const std::string base_frame = config.frame_prefix + config.base_frame;

  // Torso sensors: found by type so that sensor names may change without touching the node.
  velocimeter_adr_ = requireSensor(model, mjSENS_VELOCIMETER, "velocimeter");
  gyro_adr_ = requireSensor(model, mjSENS_GYRO, "gyro");
  accelerometer_adr_ = requireSensor(model, mjSENS_ACCELEROMETER, "accelerometer");

  // Hinges in model order, which is the observation's and the URDF's naming.
  for (int j = 0; j < model->njnt; ++j) {
    if (model->jnt_type[j] != mjJNT_HINGE) continue;
    hinges_.push_back({model->jnt_qposadr[j], model->jnt_dofadr[j]});
    joint_state_.name.push_back(mj_id2name(model, mjOBJ_JOINT, j));
  }
  joint_state_.position.resize(hinges_.size());
  joint_state_.velocity.resize(hinges_.size());
  joint_state_.effort.resize(hinges_.size());

  // One foot per force sensor on a site, paired with the torque sensor on the same site; the leg
  // is the site name without its "toe_" prefix.
  for (int i = 0; i < model->nsensor; ++i) {
    if (model->sensor_type[i] != mjSENS_FORCE || model->sensor_objtype[i] != mjOBJ_SITE) continue;
    const int site = model->sensor_objid[i];
    const std::string site_name = mj_id2name(model, mjOBJ_SITE, site);
    const int torque = sensorAddress(model, mjSENS_TORQUE, site);
    if (torque < 0) throw std::runtime_error("RobotTopics: site '" + site_name + "' has a force but no torque sensor");
    const std::string leg = site_name.rfind("toe_", 0) == 0 ? site_name.substr(4) : site_name;
    feet_.push_back({model->sensor_adr[i], torque});
    legs_.push_back(leg);
    geometry_msgs::WrenchStamped wrench;
    wrench.header.frame_id = config.frame_prefix + site_name;
    wrenches_.push_back(wrench);
    foot_pubs_.push_back(nh.advertise<geometry_msgs::WrenchStamped>("foot_force/" + leg, 10));
  }

  velocity_.header.frame_id = base_frame;
  imu_.header.frame_id = base_frame;
  base_tf_.header.frame_id = config.world_frame;
  base_tf_.child_frame_id = base_frame;

  // The moving joints of the URDF, for a frozen tf; without them a late viewer gets the base only.
  if (!config.urdf.empty()) {
    try {
      joint_frames_ = std::make_unique<JointFrames>(config.urdf, config.urdf_source);
    } catch (const std::invalid_argument& e) {
      ROS_WARN("RobotTopics: %s; a viewer that connects while the sim is paused gets the base only", e.what());
    }
  }
  // A subscriber that connects while frozen gets the last state (robot_state_publisher, rviz).
  tf_pub_ = nh.advertise<tf2_msgs::TFMessage>(
      "/tf", 100, [this](const ros::SingleSubscriberPublisher& link) {
        if (frozen_ && published_) link.publish(frozenTree());
      },
      ros::SubscriberStatusCallback());
  joint_state_pub_ = nh.advertise<sensor_msgs::JointState>(
      "joint_states", 10, [this](const ros::SingleSubscriberPublisher& link) {
        if (frozen_ && published_) link.publish(joint_state_);
      },
      ros::SubscriberStatusCallback());
  velocity_pub_ = nh.advertise<geometry_msgs::TwistStamped>("torso_velocity", 10);
  imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu", 10);
  // Ground truth, odom -> base_link (REP 105 odometry: the pose in world_frame, the twist in the
  // base frame, which is the torso's); exact, so the covariances stay 0.
  odom_.header.frame_id = config.world_frame;
  odom_.child_frame_id = base_frame;
  odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
}

void RobotTopics::publish(const mjData* d, const ros::Time& stamp) {
  // Hinges: angle, velocity and the actuators' generalised force on the hinge dof.
  joint_state_.header.stamp = stamp;
  for (size_t i = 0; i < hinges_.size(); ++i) {
    joint_state_.position[i] = d->qpos[hinges_[i].qpos];
    joint_state_.velocity[i] = d->qvel[hinges_[i].dof];
    joint_state_.effort[i] = d->qfrc_actuator[hinges_[i].dof];
  }
  joint_state_pub_.publish(joint_state_);

  // Torso frame twist: velocimeter (linear) and gyro (angular), as the observation has them.
  const mjtNum* s = d->sensordata;
  velocity_.header.stamp = stamp;
  velocity_.twist.linear.x = s[velocimeter_adr_];
  velocity_.twist.linear.y = s[velocimeter_adr_ + 1];
  velocity_.twist.linear.z = s[velocimeter_adr_ + 2];
  velocity_.twist.angular.x = s[gyro_adr_];
  velocity_.twist.angular.y = s[gyro_adr_ + 1];
  velocity_.twist.angular.z = s[gyro_adr_ + 2];
  velocity_pub_.publish(velocity_);

  // IMU: the torso's world orientation (MuJoCo quaternions are w, x, y, z), gyro, accelerometer.
  const mjtNum* q = d->xquat + 4 * base_body_;
  imu_.header.stamp = stamp;
  imu_.orientation.w = q[0];
  imu_.orientation.x = q[1];
  imu_.orientation.y = q[2];
  imu_.orientation.z = q[3];
  imu_.angular_velocity = velocity_.twist.angular;
  imu_.linear_acceleration.x = s[accelerometer_adr_];
  imu_.linear_acceleration.y = s[accelerometer_adr_ + 1];
  imu_.linear_acceleration.z = s[accelerometer_adr_ + 2];
  imu_pub_.publish(imu_);

  // Feet: the toe force/torque sensors in their site frames.
  for (size_t i = 0; i < feet_.size(); ++i) {
    geometry_msgs::WrenchStamped& w = wrenches_[i];
    w.header.stamp = stamp;
    w.wrench.force.x = s[feet_[i].force_adr];
    w.wrench.force.y = s[feet_[i].force_adr + 1];
    w.wrench.force.z = s[feet_[i].force_adr + 2];
    w.wrench.torque.x = s[feet_[i].torque_adr];
    w.wrench.torque.y = s[feet_[i].torque_adr + 1];
    w.wrench.torque.z = s[feet_[i].torque_adr + 2];
    foot_pubs_[i].publish(w);
  }

  // odom -> base_link from the free body's pose.
  const mjtNum* p = d->xpos + 3 * base_body_;
  base_tf_.header.stamp = stamp;
  base_tf_.transform.translation.x = p[0];
  base_tf_.transform.translation.y = p[1];
  base_tf_.transform.translation.z = p[2];
  base_tf_.transform.rotation = imu_.orientation;
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(base_tf_);
  tf_pub_.publish(tf);
  published_ = true;

  odom_.header.stamp = stamp;
  odom_.pose.pose.position.x = p[0];
  odom_.pose.pose.position.y = p[1];
  odom_.pose.pose.position.z = p[2];
  odom_.pose.pose.orientation = imu_.orientation;
  odom_.twist.twist = velocity_.twist;
  odom_pub_.publish(odom_);
}

tf2_msgs::TFMessage RobotTopics::frozenTree() const {
  tf2_msgs::TFMessage tree;
  if (!published_) return tree;
  tree.transforms.push_back(base_tf_);
  if (!joint_frames_) return tree;
  std::map<std::string, double> angles;
  for (size_t i = 0; i < joint_state_.name.size(); ++i) angles[joint_state_.name[i]] = joint_state_.position[i];
  for (const JointFrames::Frame& frame : joint_frames_->at(angles)) {
    geometry_msgs::TransformStamped t = tf2::eigenToTransform(frame.transform);
    t.header.stamp = base_tf_.header.stamp;
    t.header.frame_id = config_.frame_prefix + frame.parent;
    t.child_frame_id = config_.frame_prefix + frame.child;
    tree.transforms.push_back(t);
  }
  return tree;
}

}  // namespace quadruped_sim
