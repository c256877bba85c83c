#include "quadruped_mpo/core/mirror_loss.h"

#include <stdexcept>
#include <string>

#include "quadruped_mpo/core/mirror_augmentation.h"

namespace quadruped_mpo {

template <typename S>
S mirrorLoss(MatrixX<S>& grad_mean, MatrixX<S>& grad_mirrored_mean, const MatrixX<S>& mean,
             const MatrixX<S>& mirrored_mean, const quadruped_symmetry::SignedPermutation& action, S weight) {
  const Eigen::Index rows = mean.rows(), batch = mean.cols();
  if (mirrored_mean.rows() != rows || mirrored_mean.cols() != batch || grad_mean.rows() != rows ||
      grad_mean.cols() != batch || action.size() != rows) {
    throw std::invalid_argument("mirrorLoss: means " + std::to_string(rows) + "x" + std::to_string(batch) + " and " +
                                std::to_string(mirrored_mean.rows()) + "x" + std::to_string(mirrored_mean.cols()) +
                                ", gradient " + std::to_string(grad_mean.rows()) + "x" +
                                std::to_string(grad_mean.cols()) + ", action mirror of size " +
                                std::to_string(action.size()));
  }
  grad_mirrored_mean.resize(rows, batch);
  if (batch == 0) return S(0);
  const std::vector<int>& perm = action.perm();
  const std::vector<int>& sign = action.sign();
  const S scale = weight / static_cast<S>(batch);
  S total = 0;
  for (Eigen::Index j = 0; j < batch; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      // d = mu(M s)_i - (M_a mu(s))_i, (M_a mu)_i = sign_i mu_{perm_i}.
      const S d = mirrored_mean(i, j) - static_cast<S>(sign[i]) * mean(perm[i], j);
      total += d * d;
      grad_mirrored_mean(i, j) = S(2) * scale * d;
      grad_mean(perm[i], j) -= S(2) * scale * static_cast<S>(sign[i]) * d;
    }
  }
  return scale * total;
}

MirrorLoss::MirrorLoss(bool enabled, float weight, const std::optional<MpoMirror>& mirror, int observation_size,
                       int action_size)
    : enabled_(enabled), weight_(weight) {
  if (!enabled_) return;
  if (!mirror) throw std::invalid_argument("MirrorLoss: the mirror_loss condition needs a mirror");
  requireMirrorSizes(*mirror, observation_size, action_size);
  mirror_ = mirror;
}

template <typename S>
S MirrorLoss::accumulate(VectorRef<S> grad_parameters, MatrixX<S>& grad_mean, Workspace<S>& ws,
                         const GaussianPolicy<S>& policy, const MatrixX<S>& states, const MatrixX<S>& mean) const {
  if (!enabled_) return S(0);
  ws.states.resize(states.rows(), states.cols());
  for (Eigen::Index c = 0; c < states.cols(); ++c) mirror_->observation.apply(ws.states.col(c).data(), states.col(c).data());
  policy.forward(ws.policy, ws.states);
  const S loss = mirrorLoss<S>(grad_mean, ws.grad_mirrored_mean, mean, ws.policy.mean, mirror_->action,
                               static_cast<S>(weight_));
  ws.grad_stddev.setZero(ws.policy.stddev.rows(), ws.policy.stddev.cols());
  policy.backward(grad_parameters, ws.policy, ws.states, ws.grad_mirrored_mean, ws.grad_stddev);
  return loss;
}

template float mirrorLoss<float>(MatrixX<float>&, MatrixX<float>&, const MatrixX<float>&, const MatrixX<float>&,
                                 const quadruped_symmetry::SignedPermutation&, float);
template double mirrorLoss<double>(MatrixX<double>&, MatrixX<double>&, const MatrixX<double>&, const MatrixX<double>&,
                                   const quadruped_symmetry::SignedPermutation&, double);
template float MirrorLoss::accumulate<float>(VectorRef<float>, MatrixX<float>&, Workspace<float>&,
                                             const GaussianPolicy<float>&, const MatrixX<float>&,
                                             const MatrixX<float>&) const;
template double MirrorLoss::accumulate<double>(VectorRef<double>, MatrixX<double>&, Workspace<double>&,
                                               const GaussianPolicy<double>&, const MatrixX<double>&,
                                               const MatrixX<double>&) const;

}  // namespace quadruped_mpo
