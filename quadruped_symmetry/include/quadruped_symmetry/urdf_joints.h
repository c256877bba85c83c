// The joints of a URDF in the base (torso) frame at the zero configuration: what the mirror's
// geometric checks compare. ROS-free (urdfdom); no urdfdom types in this header.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace quadruped_symmetry {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

const char* toString(JointType type);

struct JointGeometry {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent_link;
  std::string child_link;
  int parent_joint = -1;               // index of the joint above this one; -1 when attached to the base
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // joint frame origin in the base frame, q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();    // unit axis in the base frame; zero for fixed joints
  bool has_position_limits = false;    // revolute and prismatic joints
  double lower = 0.0;
  double upper = 0.0;
  double effort = 0.0;                 // 0 when the URDF gives no <limit>
  double velocity = 0.0;
};

struct RobotJoints {
  std::string robot_name;
  std::string base_link;
  std::string source;                  // the file path, or the label given with the XML string
  std::vector<JointGeometry> joints;   // depth first from the base, children by joint name
};

// Reads and parses a URDF file. base_link empty: the root link. Throws std::runtime_error naming
// the file for a missing or unreadable file, malformed XML (with the line), a root element other
// than <robot>, or a URDF urdfdom refuses (with its message); std::invalid_argument for a joint
// type the mirror cannot handle (floating, planar) below the base or an unknown base_link.
RobotJoints loadUrdfFile(const std::string& path, const std::string& base_link = "");

// The same from the XML text (a robot_description parameter, say); `source` labels the errors.
RobotJoints loadUrdfString(const std::string& xml, const std::string& base_link = "",
                           const std::string& source = "URDF string");

}  // namespace quadruped_symmetry
