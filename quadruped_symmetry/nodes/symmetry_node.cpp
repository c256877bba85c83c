// symmetry_node: the sagittal mirror on the ROS graph (thin glue over quadruped_move_mirror).
//  - publishes the mirror map (quadruped_msgs/MirrorMap, latched) on mirror_map, derived from the
//    robot_description URDF and the Move environment's layout;
//  - mirrors joint_states onto mirrored/joint_states (same name order, values of the counterparts
//    with the joint signs);
//  - broadcasts odom -> mirrored/base_link, the reflection of odom -> base_link (the URDF's root,
//    fixed to the torso) about the fixed frame's x-z plane through the robot's torso, moved
//    ~offset_y along y (further while the robot reaches toward the twin, so that the two never
//    meet), so that a second robot_state_publisher (tf_prefix mirrored) draws the mirrored twin
//    beside the robot wherever it goes.
// Parameters (private, logged): symmetry_node_params.h; --help lists them with their defaults.
#include <geometry_msgs/TransformStamped.h>
#include <quadruped_msgs/MirrorMap.h>
#include <ros/ros.h>

#include "quadruped_common/node_main.h"
#include "quadruped_common/param_reader.h"
#include <sensor_msgs/JointState.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "quadruped_symmetry/link_balls.h"
#include "quadruped_symmetry/move_mirror.h"
#include "quadruped_symmetry/pose_mirror.h"
#include "quadruped_symmetry/urdf_joints.h"
#include "symmetry_node_params.h"

namespace {

using quadruped_symmetry::SagittalMirror;
using quadruped_symmetry::SignedPermutation;
using quadruped_symmetry::SymmetryNodeConfig;

constexpr const char* kNode = "symmetry_node";

quadruped_msgs::MirrorMap toMessage(const SagittalMirror& m, const std::string& frame) {
  quadruped_msgs::MirrorMap msg;
  msg.header.stamp = ros::Time::now();
  msg.header.frame_id = frame;
  msg.observation_names = m.observation_names;
  msg.observation_perm = m.observation.perm();
  msg.observation_sign.assign(m.observation.sign().begin(), m.observation.sign().end());
  msg.action_names = m.action_names;
  msg.action_perm = m.action.perm();
  msg.action_sign.assign(m.action.sign().begin(), m.action.sign().end());
  msg.joint_names = m.joint_names;
  msg.joint_perm = m.joints.perm();
  msg.joint_sign.assign(m.joints.sign().begin(), m.joints.sign().end());
  return msg;
}

class SymmetryNode {
 public:
  // The parameters, then the URDF (waited for; ROS stopping meanwhile leaves the node idle, and
  // spin returns at once), the mirror derived from it (a robot that is not mirror-symmetric throws
  // the reason), then the map and the twin.
  SymmetryNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : config_(readConfig(pnh)) {
    const std::string urdf_param = nh.resolveName(config_.robot_description_param);
    std::string urdf;
    while (ros::ok() && !nh.getParam(urdf_param, urdf)) {
      ROS_WARN_THROTTLE(5.0, "%s: waiting for the URDF in parameter %s (set it, e.g. by launching sim.launch)", kNode,
                        urdf_param.c_str());
      ros::Duration(0.2).sleep();
    }
    if (!ros::ok()) return;
    quadruped_sim::MoveEnvConfig env_config;
    env_config.model_path = config_.model_path;
    const quadruped_sim::MoveEnv env(env_config);
    mirror_ = quadruped_symmetry::deriveMoveMirrorFromUrdfString(env, urdf, "parameter " + urdf_param);
    ROS_INFO("%s: mirror of %zu observation entries, %zu actions, %zu joints (%zu pairs) derived from %s", kNode,
             mirror_.observation_names.size(), mirror_.action_names.size(), mirror_.joint_names.size(),
             mirror_.jointPairs().size(), urdf_param.c_str());
    start(nh, urdf, "parameter " + urdf_param);
  }

 private:
  static SymmetryNodeConfig readConfig(ros::NodeHandle& pnh) {
    SymmetryNodeConfig config;
    quadruped_common::ParamReader reader(pnh, kNode);
    forEachSymmetryParam(config, reader);
    reader.warnUnknown();
    reader.logSummary();
    config.validate();
    return config;
  }

  void start(ros::NodeHandle& nh, const std::string& urdf, const std::string& urdf_source) {
    // The map, latched: late subscribers (the learner, rostest) get it too.
    map_pub_ = nh.advertise<quadruped_msgs::MirrorMap>("mirror_map", 1, true);
    map_pub_.publish(toMessage(mirror_, config_.source_prefix + config_.base_frame));
    if (!config_.publish_twin) return;  // headless: nothing to draw, no tf to listen to
    // The robot as balls that hold its links' shapes: how far it reaches toward the twin. A link
    // whose frame is not known yet counts as reaching as far as its chain of joints allows.
    const auto balls = quadruped_symmetry::linkBalls(urdf, urdf_source);
    const quadruped_symmetry::RobotJoints joints = quadruped_symmetry::loadUrdfString(urdf, config_.base_frame, urdf_source);
    std::vector<double> chain(joints.joints.size(), 0.0);
    std::map<std::string, double> chain_of_link{{joints.base_link, 0.0}};
    for (std::size_t j = 0; j < joints.joints.size(); ++j) {
      const quadruped_symmetry::JointGeometry& g = joints.joints[j];
      const Eigen::Vector3d from = g.parent_joint < 0 ? Eigen::Vector3d::Zero() : joints.joints[g.parent_joint].origin;
      chain[j] = (g.parent_joint < 0 ? 0.0 : chain[g.parent_joint]) + (g.origin - from).norm();
      chain_of_link[g.child_link] = chain[j];
    }
    for (const auto& [link, shapes] : balls) {
      if (shapes.empty()) continue;
      if (link == config_.base_frame) {
        base_balls_ = shapes;
        continue;
      }
      if (chain_of_link.count(link) == 0) continue;
      double reach = 0.0;
      for (const quadruped_symmetry::LinkBall& b : shapes) reach = std::max(reach, b.centre.norm() + b.radius);
      links_.push_back({config_.source_prefix + link, shapes, chain_of_link[link] + reach});
    }
    ROS_INFO("%s: the twin stands %.2f m beside the robot (further while the robot reaches toward it, %.2f m apart at "
             "least), %zu links kept clear",
             kNode, config_.offset_y, config_.twin_clearance, links_.size());
    listener_ = std::make_unique<tf2_ros::TransformListener>(buffer_);
    joint_pub_ = nh.advertise<sensor_msgs::JointState>("mirrored/joint_states", 10);
    joint_sub_ = nh.subscribe("joint_states", 10, &SymmetryNode::onJointStates, this);
    tf_timer_ = nh.createTimer(ros::Duration(1.0 / config_.tf_rate), &SymmetryNode::onTfTimer, this);
  }

  // The mirrored joint state: same names, each value the counterpart's times the joint's sign.
  void onJointStates(const sensor_msgs::JointState::ConstPtr& in) {
    if (in->name != map_names_) {
      try {
        map_ = mirror_.jointMapFor(in->name);
        map_names_ = in->name;
      } catch (const std::invalid_argument& e) {
        ROS_WARN_THROTTLE(5.0, "%s: cannot mirror joint_states: %s", kNode, e.what());
        return;
      }
    }
    sensor_msgs::JointState out;
    out.header = in->header;
    out.name = in->name;
    const auto mirror = [&](const std::vector<double>& values, std::vector<double>* result, const char* field) {
      if (values.empty()) return true;
      if (values.size() != in->name.size()) {
        ROS_WARN_THROTTLE(5.0, "%s: joint_states has %zu names but %zu %s; dropped", kNode, in->name.size(),
                          values.size(), field);
        return false;
      }
      result->resize(values.size());
      map_.apply(result->data(), values.data());
      return true;
    };
    // Efforts are generalized forces along the joint axes: they mirror like the angles.
    if (mirror(in->position, &out.position, "positions") && mirror(in->velocity, &out.velocity, "velocities") &&
        mirror(in->effort, &out.effort, "efforts")) {
      joint_pub_.publish(out);
    }
  }

  // odom -> mirrored/base_link, once per new time at which the robot is known: the latest time at
  // which the base and every link known on tf are (robot_state_publisher sends the links a moment
  // after the sim sends the base), so that the twin's place is computed from one pose of the robot.
  void onTfTimer(const ros::TimerEvent&) {
    const std::string torso_frame = config_.source_prefix + config_.base_frame;
    ros::Time stamp;
    try {
      stamp = buffer_.lookupTransform(config_.world_frame, torso_frame, ros::Time(0)).header.stamp;
    } catch (const tf2::TransformException& e) {
      ROS_INFO_THROTTLE(10.0, "%s: waiting for %s -> %s: %s", kNode, config_.world_frame.c_str(), torso_frame.c_str(),
                        e.what());
      return;
    }
    std::vector<bool> known(links_.size(), false);
    for (std::size_t i = 0; i < links_.size(); ++i) {
      try {
        const ros::Time t = buffer_.lookupTransform(config_.world_frame, links_[i].frame, ros::Time(0)).header.stamp;
        known[i] = true;
        if (t < stamp) stamp = t;
      } catch (const tf2::TransformException&) {
      }
    }
    if (stamp == last_stamp_ && !last_stamp_.isZero()) return;
    Eigen::Isometry3d torso;
    std::vector<quadruped_symmetry::BoundingBall> balls;
    try {
      torso = tf2::transformToEigen(buffer_.lookupTransform(config_.world_frame, torso_frame, stamp));
      for (const quadruped_symmetry::LinkBall& b : base_balls_) balls.push_back({torso * b.centre, b.radius});
      for (std::size_t i = 0; i < links_.size(); ++i) {
        // The robot's balls: each link's shapes where its frame is, or about the torso with its
        // chain's reach while the link is not on tf.
        if (!known[i]) {
          balls.push_back({torso.translation(), links_[i].reach});
          continue;
        }
        const Eigen::Isometry3d world_link =
            tf2::transformToEigen(buffer_.lookupTransform(config_.world_frame, links_[i].frame, stamp));
        for (const quadruped_symmetry::LinkBall& b : links_[i].balls) balls.push_back({world_link * b.centre, b.radius});
      }
    } catch (const tf2::TransformException& e) {
      ROS_DEBUG("%s: the robot at %.3f s: %s", kNode, stamp.toSec(), e.what());
      return;
    }
    last_stamp_ = stamp;
    const double torso_y = torso.translation().y();
    const double offset = quadruped_symmetry::twinOffset(config_.offset_y, torso_y, balls, config_.twin_clearance);
    geometry_msgs::TransformStamped out = tf2::eigenToTransform(
        quadruped_symmetry::mirrorPose(torso, quadruped_symmetry::twinShift(torso_y, offset)));
    out.header.stamp = stamp.isZero() ? ros::Time::now() : stamp;
    out.header.frame_id = config_.world_frame;
    out.child_frame_id = config_.mirrored_prefix + config_.base_frame;
    broadcaster_.sendTransform(out);
  }

  SymmetryNodeConfig config_;
  SagittalMirror mirror_;
  ros::Publisher map_pub_;
  ros::Publisher joint_pub_;
  ros::Subscriber joint_sub_;
  ros::Timer tf_timer_;
  tf2_ros::Buffer buffer_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  tf2_ros::TransformBroadcaster broadcaster_;
  std::vector<std::string> map_names_;
  SignedPermutation map_;
  ros::Time last_stamp_;
  // The robot's links other than the base link: frame, its shapes' balls, how far from the base's
  // origin (the torso's) they can be (its chain of joints).
  struct Link {
    std::string frame;
    std::vector<quadruped_symmetry::LinkBall> balls;
    double reach;
  };
  std::vector<Link> links_;
  std::vector<quadruped_symmetry::LinkBall> base_balls_;  // the base link's (none for a massless root)
};

}  // namespace

int main(int argc, char** argv) {
  return quadruped_common::runNode<SymmetryNode>(argc, argv, kNode, quadruped_symmetry::symmetryNodeHelp);
}
