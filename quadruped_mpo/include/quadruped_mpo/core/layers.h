// The layers of the learner's networks, forward and backward, on batches with one sample per
// column: Linear, LayerNorm, tanh and ELU. Backward passes accumulate parameter gradients (+=) and
// overwrite input gradients, so one flat gradient vector can collect a whole network.
#pragma once

#include <cmath>

#include "quadruped_mpo/core/eigen_types.h"
#include "quadruped_mpo/core/product_precision.h"

namespace quadruped_mpo {

// LayerNorm's variance floor (PyTorch's and Sonnet's default).
constexpr double kLayerNormEpsilon = 1e-5;

// out = weight * in + bias (bias added to every column). The bias is written first and the
// product accumulated onto it: one pass less than adding it after, and no zeroing of out. Each
// product goes to oneDNN (bfloat16 or float32) when that precision is set (product_precision.h),
// else to Eigen.
template <typename S>
void linearForward(MatrixX<S>& out, const ConstMatrixRef<S>& weight, const ConstVectorRef<S>& bias,
                   const ConstMatrixRef<S>& in) {
  out.resize(weight.rows(), in.cols());
  out.colwise() = bias;
  if (!reducedPrecisionProduct<S>(out, weight, false, in, false, true)) out.noalias() += weight * in;
}

// grad_weight += grad_out * in^T, grad_bias += row sums of grad_out; grad_in = weight^T grad_out
// unless grad_in is null (the first layer needs no input gradient).
template <typename S>
void linearBackward(MatrixRef<S> grad_weight, VectorRef<S> grad_bias, MatrixX<S>* grad_in,
                    const ConstMatrixRef<S>& weight, const ConstMatrixRef<S>& in,
                    const ConstMatrixRef<S>& grad_out) {
  if (!reducedPrecisionProduct<S>(grad_weight, grad_out, false, in, true, true)) {
    grad_weight.noalias() += grad_out * in.transpose();
  }
  grad_bias.noalias() += grad_out.rowwise().sum();
  if (grad_in != nullptr) {
    grad_in->resize(weight.cols(), grad_out.cols());
    if (!reducedPrecisionProduct<S>(*grad_in, weight, true, grad_out, false, false)) {
      grad_in->noalias() = weight.transpose() * grad_out;
    }
  }
}

// Column c of in normalized: normalized.col(c) = (x - mean) / sqrt(var + eps), inv_stddev(c) =
// 1 / sqrt(var + eps) (biased variance). The shared core of the two LayerNorm forwards below.
template <typename S>
void normalizeColumn(MatrixX<S>& normalized, VectorX<S>& inv_stddev, const ConstMatrixRef<S>& in, Eigen::Index c) {
  const S mean = in.col(c).mean();
  normalized.col(c) = in.col(c).array() - mean;
  const S variance = normalized.col(c).squaredNorm() / static_cast<S>(in.rows());
  inv_stddev(c) = S(1) / std::sqrt(variance + static_cast<S>(kLayerNormEpsilon));
  normalized.col(c) *= inv_stddev(c);
}

// Per column: normalized = (x - mean) / sqrt(var + eps), out = gain * normalized + offset.
// normalized and inv_stddev are kept for the backward pass; out may be the same matrix as in.
template <typename S>
void layerNormForward(MatrixX<S>& out, MatrixX<S>& normalized, VectorX<S>& inv_stddev,
                      const ConstVectorRef<S>& gain, const ConstVectorRef<S>& offset,
                      const ConstMatrixRef<S>& in) {
  normalized.resize(in.rows(), in.cols());
  inv_stddev.resize(in.cols());
  for (Eigen::Index c = 0; c < in.cols(); ++c) normalizeColumn<S>(normalized, inv_stddev, in, c);
  out.resize(in.rows(), in.cols());
  out = (normalized.array().colwise() * gain.array()).colwise() + offset.array();
}

// Gradients of layerNormForward: grad_gain and grad_offset accumulate, grad_in is overwritten.
// With g = grad_out * gain: grad_in = inv_std * (g - mean(g) - normalized * mean(g * normalized)).
template <typename S>
void layerNormBackward(MatrixX<S>& grad_in, VectorRef<S> grad_gain, VectorRef<S> grad_offset,
                       const ConstMatrixRef<S>& grad_out, const ConstMatrixRef<S>& normalized,
                       const ConstVectorRef<S>& inv_stddev, const ConstVectorRef<S>& gain) {
  const Eigen::Index rows = grad_out.rows(), cols = grad_out.cols();
  grad_gain.noalias() += (grad_out.array() * normalized.array()).matrix().rowwise().sum();
  grad_offset.noalias() += grad_out.rowwise().sum();
  grad_in.resize(rows, cols);
  grad_in = grad_out.array().colwise() * gain.array();
  const S inv_rows = S(1) / static_cast<S>(rows);
  for (Eigen::Index c = 0; c < cols; ++c) {
    const S mean_g = grad_in.col(c).sum() * inv_rows;
    const S mean_gx = grad_in.col(c).dot(normalized.col(c)) * inv_rows;
    grad_in.col(c) = inv_stddev(c) * (grad_in.col(c).array() - mean_g - normalized.col(c).array() * mean_gx);
  }
}

// layerNormForward followed by tanhForward, fused column by column so that each column is read
// once from memory (the first layer of every network). normalized and inv_stddev as above;
// out may be the same matrix as in.
template <typename S>
void layerNormTanhForward(MatrixX<S>& out, MatrixX<S>& normalized, VectorX<S>& inv_stddev,
                          const ConstVectorRef<S>& gain, const ConstVectorRef<S>& offset,
                          const ConstMatrixRef<S>& in) {
  normalized.resize(in.rows(), in.cols());
  inv_stddev.resize(in.cols());
  out.resize(in.rows(), in.cols());
  for (Eigen::Index c = 0; c < in.cols(); ++c) {
    normalizeColumn<S>(normalized, inv_stddev, in, c);
    out.col(c) = (normalized.col(c).array() * gain.array() + offset.array()).tanh();
  }
}

// out = tanh(in), elementwise; out may be in.
template <typename S>
void tanhForward(MatrixX<S>& out, const ConstMatrixRef<S>& in) {
  out.resize(in.rows(), in.cols());
  out = in.array().tanh();
}

// grad_in = grad_out * (1 - out^2), from the forward output.
template <typename S>
void tanhBackward(MatrixX<S>& grad_in, const ConstMatrixRef<S>& grad_out, const ConstMatrixRef<S>& out) {
  grad_in.resize(out.rows(), out.cols());
  grad_in = grad_out.array() * (S(1) - out.array().square());
}

// out = x for x > 0, exp(x) - 1 otherwise (ELU with alpha 1); out may be in.
template <typename S>
void eluForward(MatrixX<S>& out, const ConstMatrixRef<S>& in) {
  out.resize(in.rows(), in.cols());
  out = in.array().max(S(0)) + (in.array().min(S(0)).exp() - S(1));
}

// grad_in = grad_out * (out > 0 ? 1 : out + 1): the derivative from the forward output alone
// (exp(x) = out + 1 for x <= 0). grad_in may be grad_out.
template <typename S>
void eluBackward(MatrixX<S>& grad_in, const ConstMatrixRef<S>& grad_out, const ConstMatrixRef<S>& out) {
  grad_in.resize(out.rows(), out.cols());
  grad_in = grad_out.array() * (out.array() > S(0)).select(S(1), out.array() + S(1));
}

// softplus(x) = log(1 + exp(x)) without overflow for large x.
template <typename S>
S softplus(S x) {
  return x > S(0) ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
}

// d softplus / dx.
template <typename S>
S sigmoid(S x) {
  return x >= S(0) ? S(1) / (S(1) + std::exp(-x)) : std::exp(x) / (S(1) + std::exp(x));
}

}  // namespace quadruped_mpo
