// The URDF's moving joints as parent -> child transforms at given joint angles, as
// robot_state_publisher computes them (origin, then the rotation about the axis): what the sim
// sends a tf listener that connects while the sim is paused, when robot_state_publisher sends
// nothing new (its joint states do not change). ROS-free (urdfdom and Eigen).
#pragma once

#include <Eigen/Geometry>

#include <map>
#include <string>
#include <vector>

namespace quadruped_sim {

class JointFrames {
 public:
  struct Frame {
    std::string joint;
    std::string parent;  // link names, unprefixed
    std::string child;
    Eigen::Isometry3d transform;  // child's frame in the parent's
  };

  // Parses the URDF text; throws std::invalid_argument naming what (source) cannot be parsed.
  JointFrames(const std::string& urdf_xml, const std::string& source);

  // The moving joints (revolute, continuous, prismatic) at the angles (or offsets) by joint name;
  // a joint missing from angles stands at 0.
  std::vector<Frame> at(const std::map<std::string, double>& angles) const;

  std::size_t size() const { return joints_.size(); }

 private:
  struct Joint {
    std::string name, parent, child;
    Eigen::Isometry3d origin;
    Eigen::Vector3d axis;
    bool prismatic;
  };
  std::vector<Joint> joints_;
};

}  // namespace quadruped_sim
