// Running normalisation of the observation (SimBa's RSNorm, the observation_normalization
// option): every network input s becomes clip((s - mean) / sqrt(var + 1e-4), -10, 10), with the
// mean and variance of the observations held in the replay (ObservationMoments).
#pragma once

#include <Eigen/Core>

#include <cstdint>

#include "quadruped_mpo/core/eigen_types.h"
#include "quadruped_symmetry/signed_permutation.h"

namespace quadruped_mpo {

// Count, per-dimension sum and sum of squares (in double) of a multiset of observations, kept
// as they come and go (the replay adds on insert and removes on eviction).
struct ObservationMoments {
  std::int64_t count = 0;
  Eigen::VectorXd sum, sum_squares;

  ObservationMoments() = default;
  explicit ObservationMoments(int size);

  int size() const { return static_cast<int>(sum.size()); }
  void add(const Eigen::Ref<const Eigen::VectorXf>& observation);
  void remove(const Eigen::Ref<const Eigen::VectorXf>& observation);
  void clear();
  // Zero vectors when count is 0; the variance is the population one, never negative.
  Eigen::VectorXd mean() const;
  Eigen::VectorXd variance() const;
  // The moments of the data together with its mirror image: mean (m + M m) / 2, variance
  // (v + P v) / 2 + ((m - M m) / 2)^2 (P: M without its signs). A normaliser built from them
  // commutes with the mirror: M normalise(s) == normalise(M s).
  ObservationMoments symmetrised(const quadruped_symmetry::SignedPermutation& mirror) const;
};

// The affine map (s - shift) * scale, clipped to [-kClip, kClip]; empty vectors: the identity
// (no clipping either), the default, so that a network without it computes what it always did.
class ObservationNormalizer {
 public:
  static constexpr double kVarianceEpsilon = 1e-4;
  static constexpr double kClip = 10.0;

  ObservationNormalizer() = default;
  // Both of the observation's size (std::invalid_argument), scale > 0 and finite.
  ObservationNormalizer(Eigen::VectorXf shift, Eigen::VectorXf scale);
  // shift = mean, scale = 1 / sqrt(var + 1e-4); the identity for no observations.
  static ObservationNormalizer fromMoments(const ObservationMoments& moments);

  bool isIdentity() const { return shift_.size() == 0; }
  const Eigen::VectorXf& shift() const { return shift_; }
  const Eigen::VectorXf& scale() const { return scale_; }

  // out = normalise(in), column by column; out has in's shape (may not alias in). Not identity.
  template <typename S>
  void apply(const ConstMatrixRef<S>& in, MatrixRef<S> out) const;
  // Into a matrix of the caller's, resized to in's shape.
  template <typename S>
  void apply(const ConstMatrixRef<S>& in, MatrixX<S>& out) const {
    out.resize(in.rows(), in.cols());
    apply<S>(in, MatrixRef<S>(out));
  }

 private:
  Eigen::VectorXf shift_, scale_;
};

}  // namespace quadruped_mpo
