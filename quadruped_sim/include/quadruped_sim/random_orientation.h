// The episode start's uniformly random torso orientation.
#pragma once

#include <random>

namespace quadruped_sim {

// A unit quaternion (w, x, y, z) uniform over rotations: a normalised 4-d standard Gaussian sample.
void randomOrientation(double quat[4], std::mt19937_64* rng);

}  // namespace quadruped_sim
