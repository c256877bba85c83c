#include "quadruped_mpo/core/categorical_critic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "quadruped_mpo/core/shape_check.h"

namespace quadruped_mpo {

template <typename S>
VectorX<S> CategoricalSupport::atomValues() const {
  return VectorX<S>::LinSpaced(atoms, static_cast<S>(value_min), static_cast<S>(value_max));
}

template <typename S>
void softmaxColumns(MatrixX<S>& probabilities, const ConstMatrixRef<S>& logits) {
  probabilities.resize(logits.rows(), logits.cols());
  for (Eigen::Index j = 0; j < logits.cols(); ++j) {
    probabilities.col(j) = (logits.col(j).array() - logits.col(j).maxCoeff()).exp();
    probabilities.col(j) /= probabilities.col(j).sum();
  }
}

template <typename S>
void expectedValues(MatrixX<S>& values, const ConstMatrixRef<S>& probabilities, const CategoricalSupport& support) {
  requireShape("categorical critic: probabilities", probabilities.rows(), 1, support.atoms, 1);
  values.noalias() = support.atomValues<S>().transpose() * probabilities;
}

template <typename S>
void categoricalProjection(MatrixX<S>& projected, const ConstMatrixRef<S>& probabilities,
                           const ConstVectorRef<S>& reward, const ConstVectorRef<S>& discount,
                           const CategoricalSupport& support) {
  const Eigen::Index atoms = support.atoms, batch = probabilities.cols();
  requireShape("categorical critic: probabilities", probabilities.rows(), 1, atoms, 1);
  requireShape("categorical critic: reward", reward.size(), 1, batch, 1);
  requireShape("categorical critic: discount", discount.size(), 1, batch, 1);
  const S vmin = static_cast<S>(support.value_min), vmax = static_cast<S>(support.value_max);
  const S spacing = (vmax - vmin) / static_cast<S>(atoms - 1);
  const VectorX<S> z = support.atomValues<S>();
  projected.setZero(atoms, batch);
  for (Eigen::Index j = 0; j < batch; ++j) {
    for (Eigen::Index k = 0; k < atoms; ++k) {
      const S tz = std::min(vmax, std::max(vmin, reward(j) + discount(j) * z(k)));
      // Position on the support in atoms, kept inside [0, atoms - 1] against rounding.
      const S position = std::min(static_cast<S>(atoms - 1), std::max(S(0), (tz - vmin) / spacing));
      const Eigen::Index lower = std::min<Eigen::Index>(atoms - 1, static_cast<Eigen::Index>(std::floor(position)));
      const S upper_share = position - static_cast<S>(lower);
      const S mass = probabilities(k, j);
      projected(lower, j) += mass * (S(1) - upper_share);
      if (upper_share > S(0)) projected(lower + 1, j) += mass * upper_share;
    }
  }
}

template <typename S>
S categoricalCrossEntropy(MatrixX<S>& grad_logits, const ConstMatrixRef<S>& logits, const ConstMatrixRef<S>& targets) {
  requireShape("categorical critic: targets", targets.rows(), targets.cols(), logits.rows(), logits.cols());
  const S inv_batch = S(1) / static_cast<S>(logits.cols());
  grad_logits.resize(logits.rows(), logits.cols());
  S loss = 0;
  for (Eigen::Index j = 0; j < logits.cols(); ++j) {
    const S top = logits.col(j).maxCoeff();
    grad_logits.col(j) = (logits.col(j).array() - top).exp();
    const S total = grad_logits.col(j).sum();
    const S log_total = std::log(total);
    // log p_k = logit_k - top - log(total).
    loss -= (targets.col(j).array() * (logits.col(j).array() - top - log_total)).sum();
    grad_logits.col(j) = (grad_logits.col(j) / total - targets.col(j)) * inv_batch;
  }
  return loss * inv_batch;
}

#define QUADRUPED_MPO_INSTANTIATE_CATEGORICAL(S)                                                                    \
  template VectorX<S> CategoricalSupport::atomValues<S>() const;                                                   \
  template void softmaxColumns<S>(MatrixX<S>&, const ConstMatrixRef<S>&);                                          \
  template void expectedValues<S>(MatrixX<S>&, const ConstMatrixRef<S>&, const CategoricalSupport&);               \
  template void categoricalProjection<S>(MatrixX<S>&, const ConstMatrixRef<S>&, const ConstVectorRef<S>&,          \
                                         const ConstVectorRef<S>&, const CategoricalSupport&);                     \
  template S categoricalCrossEntropy<S>(MatrixX<S>&, const ConstMatrixRef<S>&, const ConstMatrixRef<S>&);
QUADRUPED_MPO_INSTANTIATE_CATEGORICAL(float)
QUADRUPED_MPO_INSTANTIATE_CATEGORICAL(double)
#undef QUADRUPED_MPO_INSTANTIATE_CATEGORICAL

}  // namespace quadruped_mpo
