// Standard normal samples from a 64-bit engine's raw output (Box-Muller in float, vectorised,
// no cached second value): the same numbers on every standard library, and the engine alone is
// the whole random state a checkpoint must keep.
#pragma once

#include <Eigen/Core>

#include <random>

namespace quadruped_mpo {

// Fills every entry of out (at its current size) with an independent N(0, 1) sample; 24-bit
// uniforms bound the samples by sqrt(2 * 24 ln 2) = 5.77.
void fillStandardNormal(Eigen::MatrixXf& out, std::mt19937_64& rng);

}  // namespace quadruped_mpo
