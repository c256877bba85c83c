#include "quadruped_mpo/core/adam.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace quadruped_mpo {

void adamStep(Eigen::VectorXf& parameters, AdamState& state, const Eigen::VectorXf& gradient,
              const AdamSettings& s) {
  if (gradient.size() != parameters.size() || state.first_moment.size() != parameters.size() ||
      state.second_moment.size() != parameters.size()) {
    throw std::invalid_argument("adamStep: " + std::to_string(parameters.size()) + " parameters, " +
                                std::to_string(gradient.size()) + " gradients, moments of " +
                                std::to_string(state.first_moment.size()) + "/" +
                                std::to_string(state.second_moment.size()));
  }
  ++state.steps;
  // Bias corrections in double: beta^t underflows gracefully and stays exact for small t.
  const double t = static_cast<double>(state.steps);
  const float step = static_cast<float>(s.learning_rate / (1.0 - std::pow(double(s.beta1), t)));
  const float inv_sqrt_bc2 = static_cast<float>(1.0 / std::sqrt(1.0 - std::pow(double(s.beta2), t)));
  // One fused pass: both moments, then the update.
  state.first_moment = s.beta1 * state.first_moment + (1.0f - s.beta1) * gradient;
  state.second_moment = s.beta2 * state.second_moment + (1.0f - s.beta2) * gradient.cwiseAbs2();
  parameters.array() -=
      step * state.first_moment.array() / (state.second_moment.array().sqrt() * inv_sqrt_bc2 + s.epsilon);
}

float clipByGlobalNorm(Eigen::VectorXf& gradient, float max_norm) {
  const double norm = std::sqrt(gradient.cast<double>().squaredNorm());
  if (norm > max_norm) gradient *= static_cast<float>(max_norm / norm);
  return static_cast<float>(norm);
}

}  // namespace quadruped_mpo
