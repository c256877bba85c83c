// The shapes of a URDF's links as balls in the link frames: what the symmetry node keeps the
// mirrored twin clear of the robot with. ROS-free (urdfdom); no urdfdom types in this header.
#pragma once

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace quadruped_symmetry {

// A ball in a link's frame that holds one of its shapes.
struct LinkBall {
  Eigen::Vector3d centre;  // the shape's origin in the link frame
  double radius;           // sphere: r; cylinder: sqrt(r^2 + (l/2)^2); box: half its diagonal; mesh: its
                           // largest scale (a mesh is taken to lie in the unit ball of its frame, as the
                           // shipped unit_sphere.stl does)
};

// One ball per visual and collision shape of each link (none for a link without shapes). Throws
// std::runtime_error naming source when urdfdom refuses the XML.
std::map<std::string, std::vector<LinkBall>> linkBalls(const std::string& xml, const std::string& source = "URDF string");

}  // namespace quadruped_symmetry
