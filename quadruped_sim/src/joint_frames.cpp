#include "quadruped_sim/joint_frames.h"

#include <urdf_parser/urdf_parser.h>

#include <stdexcept>

namespace quadruped_sim {

JointFrames::JointFrames(const std::string& urdf_xml, const std::string& source) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::invalid_argument("JointFrames: " + source + " is not a URDF robot");
  for (const auto& entry : model->joints_) {
    const urdf::Joint& joint = *entry.second;
    if (joint.type != urdf::Joint::REVOLUTE && joint.type != urdf::Joint::CONTINUOUS &&
        joint.type != urdf::Joint::PRISMATIC) {
      continue;
    }
    const urdf::Pose& pose = joint.parent_to_joint_origin_transform;
    Joint j;
    j.name = joint.name;
    j.parent = joint.parent_link_name;
    j.child = joint.child_link_name;
    j.origin = Eigen::Isometry3d::Identity();
    j.origin.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
    j.origin.linear() =
        Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).toRotationMatrix();
    j.axis = Eigen::Vector3d(joint.axis.x, joint.axis.y, joint.axis.z);
    if (j.axis.norm() == 0.0) throw std::invalid_argument("JointFrames: " + source + ": joint " + j.name + " has no axis");
    j.axis.normalize();
    j.prismatic = joint.type == urdf::Joint::PRISMATIC;
    joints_.push_back(j);
  }
}

std::vector<JointFrames::Frame> JointFrames::at(const std::map<std::string, double>& angles) const {
  std::vector<Frame> frames;
  frames.reserve(joints_.size());
  for (const Joint& j : joints_) {
    const auto found = angles.find(j.name);
    const double q = found == angles.end() ? 0.0 : found->second;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.prismatic) {
      motion.translation() = q * j.axis;
    } else {
      motion.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
    }
    frames.push_back({j.name, j.parent, j.child, j.origin * motion});
  }
  return frames;
}

}  // namespace quadruped_sim
