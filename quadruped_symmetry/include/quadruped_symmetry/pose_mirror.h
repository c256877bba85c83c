// The mirror image of a rigid pose under a reflection y -> c - y of the world: what places the
// mirrored robot (the twin) next to the original in rviz.
#pragma once

#include <Eigen/Geometry>

#include <vector>

namespace quadruped_symmetry {

// R T R with R = diag(1, -1, 1) (a reflection conjugating a proper rigid transform is proper
// again: rotation R Q R, translation R p), then shifted by `offset_y` along the world's y: the
// reflection about the plane y = offset_y / 2. The quaternion (w, x, y, z) becomes (w, -x, y, -z).
Eigen::Isometry3d mirrorPose(const Eigen::Isometry3d& pose, double offset_y = 0.0);

// The twin beside a robot whose torso stands at torso_y: the reflection about the world's x-z
// plane through the torso, moved `offset` along y, is mirrorPose(pose, twinShift(torso_y, offset)).
// It puts the twin's torso `offset` beside the robot's (same x, z), whatever the robot's y, and
// each link of the twin where that reflection puts its counterpart.
inline double twinShift(double torso_y, double offset) { return 2.0 * torso_y + offset; }

// A ball that holds a part of the robot: its centre in the world and its radius.
struct BoundingBall {
  Eigen::Vector3d centre;
  double radius;
};

// How far beside the torso the twin must stand so that no ball of the robot meets a ball of the
// twin: the robot reaches reach = max over its balls of s (centre.y - torso_y) + radius toward the
// twin's side (s, the sign of offset; + for 0), its mirror image as far back, so the offset is
// s * max(|offset|, 2 reach + clearance). offset is kept while the robot stays clear of it.
double twinOffset(double offset, double torso_y, const std::vector<BoundingBall>& robot, double clearance);

}  // namespace quadruped_symmetry
