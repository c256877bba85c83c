#include "quadruped_symmetry/pose_mirror.h"

#include <algorithm>
#include <cmath>

namespace quadruped_symmetry {

Eigen::Isometry3d mirrorPose(const Eigen::Isometry3d& pose, double offset_y) {
  const Eigen::Matrix3d reflect = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = reflect * pose.linear() * reflect;
  out.translation() = reflect * pose.translation() + Eigen::Vector3d(0.0, offset_y, 0.0);
  return out;
}

double twinOffset(double offset, double torso_y, const std::vector<BoundingBall>& robot, double clearance) {
  const double side = offset < 0.0 ? -1.0 : 1.0;
  double reach = 0.0;
  for (const BoundingBall& ball : robot) reach = std::max(reach, side * (ball.centre.y() - torso_y) + ball.radius);
  return side * std::max(std::abs(offset), 2.0 * reach + clearance);
}

}  // namespace quadruped_symmetry
