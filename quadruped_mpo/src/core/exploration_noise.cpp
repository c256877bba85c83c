#include "quadruped_mpo/core/exploration_noise.h"

#include <cmath>

#include "quadruped_mpo/core/random_normal.h"

namespace quadruped_mpo {

ExplorationNoise::ExplorationNoise(int dim, float correlation)
    : correlation_(correlation), draw_(dim, 1), state_(Eigen::VectorXf::Zero(dim)) {}

const Eigen::VectorXf& ExplorationNoise::next(std::mt19937_64& rng) {
  fillStandardNormal(draw_, rng);
  // The first draw of an episode (and every draw of white noise) is the normal draw itself, so
  // that c = 0 acts exactly as the plain Gaussian policy.
  if (!started_ || correlation_ == 0.0f) {
    state_ = draw_.col(0);
  } else {
    state_ = correlation_ * state_ + std::sqrt(1.0f - correlation_ * correlation_) * draw_.col(0);
  }
  started_ = true;
  return state_;
}

}  // namespace quadruped_mpo
