#include "quadruped_mpo/core/mpo_losses.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "quadruped_mpo/core/layers.h"
#include "quadruped_mpo/core/shape_check.h"

namespace quadruped_mpo {

namespace {

constexpr double kHalfLogTwoPi = 0.91893853320467274178;

}  // namespace

template <typename S>
S dualValue(S raw) {
  return softplus<S>(raw) + static_cast<S>(1e-8);
}

template <typename S>
S dualDerivative(S raw) {
  return sigmoid<S>(raw);
}

template <typename S>
void expectedSarsaTargets(VectorX<S>& targets, const ConstVectorRef<S>& reward, const ConstVectorRef<S>& discount,
                          const ConstMatrixRef<S>& q_samples) {
  requireShape("reward", reward.size(), 1, q_samples.cols(), 1);
  requireShape("discount", discount.size(), 1, q_samples.cols(), 1);
  targets = reward.array() + discount.array() * q_samples.colwise().mean().transpose().array();
}

template <typename S>
S criticLoss(MatrixX<S>& grad_q, const ConstMatrixRef<S>& q, const ConstVectorRef<S>& targets) {
  requireShape("critic targets", targets.size(), 1, q.cols(), 1);
  requireShape("critic values", q.rows(), q.cols(), 1, targets.size());
  const S inv_batch = S(1) / static_cast<S>(q.cols());
  grad_q = (q - targets.transpose()) * inv_batch;
  return S(0.5) * (q - targets.transpose()).squaredNorm() * inv_batch;
}

template <typename S>
EStepResult<S> eStep(MatrixX<S>& weights, const ConstMatrixRef<S>& values, S temperature, S epsilon) {
  const Eigen::Index n = values.rows(), batch = values.cols();
  weights.resize(n, batch);
  const S log_n = std::log(static_cast<S>(n));
  S sum_logsumexp = 0, sum_kl = 0;
  // Per state: a stable log-sum-exp of values / eta, the softmax, and the weights' KL from uniform.
  for (Eigen::Index j = 0; j < batch; ++j) {
    auto scaled = (values.col(j) / temperature).array();
    const S top = scaled.maxCoeff();
    weights.col(j) = (scaled - top).exp();
    const S total = weights.col(j).sum();
    const S log_total = std::log(total);
    weights.col(j) /= total;
    sum_logsumexp += top + log_total;
    // log(N w_i) = log N + (scaled_i - top) - log(total): no cancellation of large values, and
    // exact also where w_i underflows to 0.
    sum_kl += (weights.col(j).array() * ((scaled - top) - log_total + log_n)).sum();
  }
  const S inv_batch = S(1) / static_cast<S>(batch);
  EStepResult<S> result;
  result.temperature_loss = temperature * (epsilon + sum_logsumexp * inv_batch - log_n);
  result.kl = sum_kl * inv_batch;
  // d/d eta [eta * lse(Q / eta)] = lse - sum_i w_i Q_i / eta = entropy(w) = log N - KL(w || uniform),
  // so the gradient is epsilon - KL, computed without the cancellation of the first form.
  result.temperature_gradient = epsilon - result.kl;
  return result;
}

template <typename S>
void actionPenaltyCosts(MatrixX<S>& costs, const ConstMatrixRef<S>& actions, int samples_per_state) {
  if (samples_per_state < 1 || actions.cols() % samples_per_state != 0) {
    throw std::invalid_argument("actionPenaltyCosts: " + std::to_string(actions.cols()) +
                                " sampled actions are not a multiple of " + std::to_string(samples_per_state));
  }
  costs.resize(samples_per_state, actions.cols() / samples_per_state);
  for (Eigen::Index c = 0; c < actions.cols(); ++c) {
    const auto a = actions.col(c).array();
    costs.data()[c] = -(a - a.max(S(-1)).min(S(1))).matrix().norm();
  }
}

template <typename S>
MStepResult<S> mStep(MatrixX<S>& grad_mean, MatrixX<S>& grad_stddev, const ConstMatrixRef<S>& mean,
                     const ConstMatrixRef<S>& stddev, const ConstMatrixRef<S>& target_mean,
                     const ConstMatrixRef<S>& target_stddev, const ConstMatrixRef<S>& actions,
                     const ConstMatrixRef<S>& weights, const ConstVectorRef<S>& alpha_mean,
                     const ConstVectorRef<S>& alpha_stddev, S epsilon_mean, S epsilon_stddev) {
  const Eigen::Index dims = mean.rows(), batch = mean.cols(), n = weights.rows();
  requireShape("M-step stddev", stddev.rows(), stddev.cols(), dims, batch);
  requireShape("M-step target mean", target_mean.rows(), target_mean.cols(), dims, batch);
  requireShape("M-step target stddev", target_stddev.rows(), target_stddev.cols(), dims, batch);
  requireShape("M-step weights", weights.rows(), weights.cols(), n, batch);
  requireShape("M-step actions", actions.rows(), actions.cols(), dims, n * batch);
  requireShape("alpha_mean", alpha_mean.size(), 1, dims, 1);
  requireShape("alpha_stddev", alpha_stddev.size(), 1, dims, 1);
  const S inv_batch = S(1) / static_cast<S>(batch);
  grad_mean.resize(dims, batch);
  grad_stddev.resize(dims, batch);
  MStepResult<S> r;
  r.kl_mean = VectorX<S>::Zero(dims);
  r.kl_stddev = VectorX<S>::Zero(dims);
  S weighted_log_prob = 0;
  Eigen::Array<S, Eigen::Dynamic, 1> sum_diff(dims), sum_sq_online(dims), sum_sq_target(dims);
  for (Eigen::Index j = 0; j < batch; ++j) {
    const auto mu = mean.col(j).array(), sigma = stddev.col(j).array();
    const auto mu_t = target_mean.col(j).array(), sigma_t = target_stddev.col(j).array();
    // Weighted sums over the samples: w (a - mu), w (a - mu)^2, w (a - mu_t)^2.
    sum_diff.setZero();
    sum_sq_online.setZero();
    sum_sq_target.setZero();
    S sum_w = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const S w = weights(i, j);
      const auto a = actions.col(j * n + i).array();
      sum_w += w;
      sum_diff += w * (a - mu);
      sum_sq_online += w * (a - mu).square();
      sum_sq_target += w * (a - mu_t).square();
    }
    const auto var_t = sigma_t.square();
    const auto var = sigma.square();
    // sum_i w_i [log N(a_i; mu, sigma_t) + log N(a_i; mu_t, sigma)], summed over dimensions.
    weighted_log_prob += (-S(0.5) * sum_sq_online / var_t - sum_w * (sigma_t.log() + S(kHalfLogTwoPi))).sum() +
                         (-S(0.5) * sum_sq_target / var - sum_w * (sigma.log() + S(kHalfLogTwoPi))).sum();
    // Closed-form Gaussian KLs, per dimension.
    const auto kl_mu = (mu - mu_t).square() / (S(2) * var_t);
    const auto kl_sigma = (sigma / sigma_t).log() + var_t / (S(2) * var) - S(0.5);
    r.kl_mean.array() += kl_mu;
    r.kl_stddev.array() += kl_sigma;
    // Gradients of -(1/B) sum_i w_i [...] plus the KL penalties' gradients.
    grad_mean.col(j) = inv_batch * (-sum_diff / var_t + alpha_mean.array() * (mu - mu_t) / var_t);
    grad_stddev.col(j) = inv_batch * (-(sum_sq_target / (var * sigma) - sum_w / sigma) +
                                      alpha_stddev.array() * (S(1) / sigma - var_t / (var * sigma)));
  }
  r.kl_mean *= inv_batch;
  r.kl_stddev *= inv_batch;
  r.policy_loss = -weighted_log_prob * inv_batch;
  r.kl_loss = alpha_mean.dot(r.kl_mean) + alpha_stddev.dot(r.kl_stddev);
  r.alpha_mean_gradient = (epsilon_mean - r.kl_mean.array()).matrix();
  r.alpha_stddev_gradient = (epsilon_stddev - r.kl_stddev.array()).matrix();
  r.alpha_loss = alpha_mean.dot(r.alpha_mean_gradient) + alpha_stddev.dot(r.alpha_stddev_gradient);
  return r;
}

// The float instances serve the learner, the double ones the finite-difference tests.
#define QUADRUPED_MPO_INSTANTIATE_LOSSES(S)                                                                     \
  template S dualValue<S>(S);                                                                                   \
  template S dualDerivative<S>(S);                                                                              \
  template void expectedSarsaTargets<S>(VectorX<S>&, const ConstVectorRef<S>&, const ConstVectorRef<S>&,        \
                                        const ConstMatrixRef<S>&);                                              \
  template S criticLoss<S>(MatrixX<S>&, const ConstMatrixRef<S>&, const ConstVectorRef<S>&);                    \
  template EStepResult<S> eStep<S>(MatrixX<S>&, const ConstMatrixRef<S>&, S, S);                                \
  template void actionPenaltyCosts<S>(MatrixX<S>&, const ConstMatrixRef<S>&, int);                              \
  template MStepResult<S> mStep<S>(MatrixX<S>&, MatrixX<S>&, const ConstMatrixRef<S>&, const ConstMatrixRef<S>&, \
                                   const ConstMatrixRef<S>&, const ConstMatrixRef<S>&, const ConstMatrixRef<S>&, \
                                   const ConstMatrixRef<S>&, const ConstVectorRef<S>&, const ConstVectorRef<S>&, \
                                   S, S);
QUADRUPED_MPO_INSTANTIATE_LOSSES(float)
QUADRUPED_MPO_INSTANTIATE_LOSSES(double)
#undef QUADRUPED_MPO_INSTANTIATE_LOSSES

}  // namespace quadruped_mpo
