#include "quadruped_mpo/core/observation_normalizer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quadruped_mpo {

ObservationMoments::ObservationMoments(int size)
    : sum(Eigen::VectorXd::Zero(size)), sum_squares(Eigen::VectorXd::Zero(size)) {}

// One observation in (or out): its entries and their squares in double.
void ObservationMoments::add(const Eigen::Ref<const Eigen::VectorXf>& observation) {
  const Eigen::VectorXd x = observation.cast<double>();
  sum += x;
  sum_squares += x.cwiseAbs2();
  ++count;
}

void ObservationMoments::remove(const Eigen::Ref<const Eigen::VectorXf>& observation) {
  const Eigen::VectorXd x = observation.cast<double>();
  sum -= x;
  sum_squares -= x.cwiseAbs2();
  --count;
}

void ObservationMoments::clear() {
  count = 0;
  sum.setZero();
  sum_squares.setZero();
}

Eigen::VectorXd ObservationMoments::mean() const {
  if (count == 0) return Eigen::VectorXd::Zero(size());
  return sum / static_cast<double>(count);
}

// E[x^2] - E[x]^2, clamped at 0 against rounding.
Eigen::VectorXd ObservationMoments::variance() const {
  if (count == 0) return Eigen::VectorXd::Zero(size());
  const Eigen::VectorXd m = mean();
  return (sum_squares / static_cast<double>(count) - m.cwiseAbs2()).cwiseMax(0.0);
}

// The union of the data and its mirror image: twice the count, sums mirrored (the squares'
// signs drop out, so they are only permuted).
ObservationMoments ObservationMoments::symmetrised(const quadruped_symmetry::SignedPermutation& mirror) const {
  if (mirror.size() != size()) {
    throw std::invalid_argument("ObservationMoments::symmetrised: mirror of size " + std::to_string(mirror.size()) +
                                " for moments of size " + std::to_string(size()));
  }
  ObservationMoments out(size());
  out.count = 2 * count;
  for (int i = 0; i < size(); ++i) {
    const int p = mirror.perm()[static_cast<std::size_t>(i)];
    out.sum[i] = sum[i] + mirror.sign()[static_cast<std::size_t>(i)] * sum[p];
    out.sum_squares[i] = sum_squares[i] + sum_squares[p];
  }
  return out;
}

ObservationNormalizer::ObservationNormalizer(Eigen::VectorXf shift, Eigen::VectorXf scale)
    : shift_(std::move(shift)), scale_(std::move(scale)) {
  if (shift_.size() != scale_.size()) {
    throw std::invalid_argument("ObservationNormalizer: shift of " + std::to_string(shift_.size()) +
                                " entries, scale of " + std::to_string(scale_.size()));
  }
  if (!shift_.allFinite() || !scale_.allFinite() || (scale_.array() <= 0.0f).any()) {
    throw std::invalid_argument("ObservationNormalizer: shift and scale must be finite, scale > 0");
  }
}

ObservationNormalizer ObservationNormalizer::fromMoments(const ObservationMoments& moments) {
  if (moments.count == 0) return ObservationNormalizer();
  const Eigen::VectorXd scale = (moments.variance().array() + kVarianceEpsilon).rsqrt();
  return ObservationNormalizer(moments.mean().cast<float>(), scale.cast<float>());
}

// Per entry (s - shift) * scale in the network's precision, then the clip.
template <typename S>
void ObservationNormalizer::apply(const ConstMatrixRef<S>& in, MatrixRef<S> out) const {
  if (in.rows() != shift_.size() || out.rows() != in.rows() || out.cols() != in.cols()) {
    throw std::invalid_argument("ObservationNormalizer::apply: input " + std::to_string(in.rows()) + "x" +
                                std::to_string(in.cols()) + ", output " + std::to_string(out.rows()) + "x" +
                                std::to_string(out.cols()) + ", normaliser of " + std::to_string(shift_.size()));
  }
  const VectorX<S> shift = shift_.cast<S>(), scale = scale_.cast<S>();
  const S clip = static_cast<S>(kClip);
  for (Eigen::Index c = 0; c < in.cols(); ++c) {
    out.col(c) = ((in.col(c) - shift).cwiseProduct(scale)).cwiseMax(-clip).cwiseMin(clip);
  }
}

template void ObservationNormalizer::apply<float>(const ConstMatrixRef<float>&, MatrixRef<float>) const;
template void ObservationNormalizer::apply<double>(const ConstMatrixRef<double>&, MatrixRef<double>) const;

}  // namespace quadruped_mpo
