// The mirror image of a rigid pose under the reflection y -> -y of the world: what places the
// mirrored robot's torso next to the original in rviz.
#pragma once

#include <Eigen/Geometry>

namespace quadruped_symmetry {

// R T R with R = diag(1, -1, 1) (a reflection conjugating a proper rigid transform is proper
// again: rotation R Q R, translation R p), then shifted by `offset_y` along the world's y so that
// both robots can be seen side by side. The quaternion (w, x, y, z) becomes (w, -x, y, -z).
Eigen::Isometry3d mirrorPose(const Eigen::Isometry3d& pose, double offset_y = 0.0);

}  // namespace quadruped_symmetry
