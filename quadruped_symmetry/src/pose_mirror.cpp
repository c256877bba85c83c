#include "quadruped_symmetry/pose_mirror.h"

namespace quadruped_symmetry {

Eigen::Isometry3d mirrorPose(const Eigen::Isometry3d& pose, double offset_y) {
  const Eigen::Matrix3d reflect = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = reflect * pose.linear() * reflect;
  out.translation() = reflect * pose.translation() + Eigen::Vector3d(0.0, offset_y, 0.0);
  return out;
}

}  // namespace quadruped_symmetry
