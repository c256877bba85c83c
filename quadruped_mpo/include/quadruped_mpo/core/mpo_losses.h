// The MPO losses as free functions on batches (Abdolmaleki et al. 2018 with the decoupled,
// per-dimension KL of 1812.02256; the formulas of shared/reference/mpo.md). Sampled quantities
// are N x B matrices (column j: the N samples of state j); sampled actions are A x N*B, state-major
// (column j * N + i), as the learner draws them.
#pragma once

#include "quadruped_mpo/core/eigen_types.h"

namespace quadruped_mpo {

// A dual variable kept unconstrained: its value is softplus(raw) + 1e-8.
template <typename S>
S dualValue(S raw);
// d dualValue / d raw = sigmoid(raw).
template <typename S>
S dualDerivative(S raw);

// Expected-SARSA targets y_j = reward_j + discount_j * mean_i Q_target(s'_j, a_ij).
template <typename S>
void expectedSarsaTargets(VectorX<S>& targets, const ConstVectorRef<S>& reward, const ConstVectorRef<S>& discount,
                          const ConstMatrixRef<S>& q_samples);

// Critic loss mean_j 0.5 (y_j - q_j)^2 over the columns of q (1 x B); grad_q = d loss / d q.
template <typename S>
S criticLoss(MatrixX<S>& grad_q, const ConstMatrixRef<S>& q, const ConstVectorRef<S>& targets);

template <typename S>
struct EStepResult {
  S temperature_loss = 0;      // eta * (epsilon + mean_j logsumexp_i(Q_ij / eta) - log N)
  S temperature_gradient = 0;  // d temperature_loss / d eta
  // mean_j sum_i w_ij log(N w_ij): KL of the E-step weights from uniform over the N samples,
  // the quantity the temperature dual holds at epsilon (Acme's kl_q_rel times epsilon).
  S kl = 0;
};

// E-step: weights w_ij = softmax_i(values_ij / temperature) per column (no gradient through the
// values), the temperature dual and its gradient. Also used for the action penalisation's costs.
template <typename S>
EStepResult<S> eStep(MatrixX<S>& weights, const ConstMatrixRef<S>& values, S temperature, S epsilon);

// Action-penalisation costs c_ij = -|| a_ij - clip(a_ij, -1, 1) || (N x B).
template <typename S>
void actionPenaltyCosts(MatrixX<S>& costs, const ConstMatrixRef<S>& actions, int samples_per_state);

template <typename S>
struct MStepResult {
  // -mean_j sum_i w_ij [log pi_mu(a_ij | s_j) + log pi_sigma(a_ij | s_j)], with
  // pi_mu = N(mean, target_stddev) and pi_sigma = N(target_mean, stddev).
  S policy_loss = 0;
  // sum_d alpha_mean_d KL_mean_d + alpha_stddev_d KL_stddev_d (the alphas held constant).
  S kl_loss = 0;
  // Per action dimension, batch means: KL(pi_target || pi_mu) and KL(pi_target || pi_sigma).
  VectorX<S> kl_mean, kl_stddev;
  // sum_d alpha_mean_d (eps_mean - KL_mean_d) + alpha_stddev_d (eps_stddev - KL_stddev_d), and its
  // gradients w.r.t. each alpha (the KLs held constant): eps - KL_d.
  S alpha_loss = 0;
  VectorX<S> alpha_mean_gradient, alpha_stddev_gradient;
};

// Decoupled M-step with per-dimension KL constraints. mean, stddev: the online policy; target_*:
// the target policy; all A x B at the same states. actions: A x N*B, weights: N x B.
// grad_mean and grad_stddev are set to d (policy_loss + kl_loss) / d mean and / d stddev.
template <typename S>
MStepResult<S> mStep(MatrixX<S>& grad_mean, MatrixX<S>& grad_stddev, const ConstMatrixRef<S>& mean,
                     const ConstMatrixRef<S>& stddev, const ConstMatrixRef<S>& target_mean,
                     const ConstMatrixRef<S>& target_stddev, const ConstMatrixRef<S>& actions,
                     const ConstMatrixRef<S>& weights, const ConstVectorRef<S>& alpha_mean,
                     const ConstVectorRef<S>& alpha_stddev, S epsilon_mean, S epsilon_stddev);

}  // namespace quadruped_mpo
