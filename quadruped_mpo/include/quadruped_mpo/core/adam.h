// Adam on a flat parameter vector (PyTorch's form: bias-corrected moments, eps added to the
// corrected root), and clipping of a gradient to a maximum global norm.
#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace quadruped_mpo {

struct AdamSettings {
  float learning_rate = 1e-4f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float epsilon = 1e-8f;
};

// The optimiser's state for one parameter vector: first and second moments and the step count.
struct AdamState {
  Eigen::VectorXf first_moment;
  Eigen::VectorXf second_moment;
  std::int64_t steps = 0;

  // Zero moments for n parameters.
  explicit AdamState(Eigen::Index n = 0)
      : first_moment(Eigen::VectorXf::Zero(n)), second_moment(Eigen::VectorXf::Zero(n)) {}
};

// One Adam step: parameters -= lr * m_hat / (sqrt(v_hat) + eps). Sizes must agree
// (std::invalid_argument).
void adamStep(Eigen::VectorXf& parameters, AdamState& state, const Eigen::VectorXf& gradient,
              const AdamSettings& settings);

// The gradient's L2 norm (accumulated in double); when it exceeds max_norm the gradient is scaled
// down to max_norm (tf.clip_by_global_norm). Returns the norm before clipping.
float clipByGlobalNorm(Eigen::VectorXf& gradient, float max_norm);

}  // namespace quadruped_mpo
