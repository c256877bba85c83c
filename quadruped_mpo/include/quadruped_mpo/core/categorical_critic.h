// The distributional (categorical) critic of Acme's DMPO (C51, Bellemare et al. 2017): the
// critic's N outputs are logits over atoms z_k evenly spaced on [value_min, value_max], its value
// Q = sum_k softmax(logits)_k z_k. Distributions are N x B matrices, one column per sample.
#pragma once

#include "quadruped_mpo/core/eigen_types.h"

namespace quadruped_mpo {

// The fixed support of a categorical critic; atoms <= 1: a scalar critic (no support).
struct CategoricalSupport {
  int atoms = 1;
  double value_min = 0;
  double value_max = 0;

  bool categorical() const { return atoms >= 2; }
  // z_k = value_min + k (value_max - value_min) / (atoms - 1).
  template <typename S>
  VectorX<S> atomValues() const;
};

// probabilities = softmax of each column of logits (a stable exp after subtracting the column's max).
template <typename S>
void softmaxColumns(MatrixX<S>& probabilities, const ConstMatrixRef<S>& logits);

// values(0, j) = sum_k probabilities(k, j) z_k: 1 x B.
template <typename S>
void expectedValues(MatrixX<S>& values, const ConstMatrixRef<S>& probabilities, const CategoricalSupport& support);

// The C51 projection of the n-step target distribution reward_j + discount_j * Z_j onto the
// support: the mass of atom k moves to tz = clip(reward_j + discount_j z_k, value_min, value_max),
// split linearly between the two atoms around it (all of it to one atom tz falls on). Each column
// of projected sums to the mass of its column of probabilities.
template <typename S>
void categoricalProjection(MatrixX<S>& projected, const ConstMatrixRef<S>& probabilities,
                           const ConstVectorRef<S>& reward, const ConstVectorRef<S>& discount,
                           const CategoricalSupport& support);

// Cross-entropy -mean_j sum_k targets(k, j) log softmax(logits)_k over the columns (a stable
// log-softmax); grad_logits = d loss / d logits = (softmax(logits) - targets) / B.
template <typename S>
S categoricalCrossEntropy(MatrixX<S>& grad_logits, const ConstMatrixRef<S>& logits, const ConstMatrixRef<S>& targets);

}  // namespace quadruped_mpo
