#include "quadruped_mpo/core/equivariant_networks.h"

#include <stdexcept>
#include <string>

#include "quadruped_mpo/core/mirror_augmentation.h"

namespace quadruped_mpo {

void makeEquivariant(bool enabled, const std::optional<MpoMirror>& mirror, GaussianPolicy<float>& policy,
                     Critic<float>& critic) {
  if (!enabled) return;
  if (!mirror) throw std::invalid_argument("makeEquivariant: the equivariant condition needs a mirror");
  requireMirrorSizes(*mirror, policy.observationSize(), policy.actionSize());
  policy.setMirror(mirror);
  critic.setMirror(mirror);
}

template <typename S>
void appendMirrored(MatrixX<S>& out, const ConstMatrixRef<S>& in, const quadruped_symmetry::SignedPermutation& p) {
  if (in.rows() != p.size()) {
    throw std::invalid_argument("appendMirrored: " + std::to_string(in.rows()) + " rows, mirror of size " +
                                std::to_string(p.size()));
  }
  const Eigen::Index cols = in.cols();
  out.resize(in.rows(), 2 * cols);
  out.leftCols(cols) = in;
  // Mapped from the copy in out's left half: its columns are contiguous whatever in is.
  for (Eigen::Index c = 0; c < cols; ++c) p.apply(out.col(cols + c).data(), out.col(c).data());
}

template <typename S>
void averageWithMirror(MatrixX<S>& out, const MatrixX<S>& in, const quadruped_symmetry::SignedPermutation& p,
                       bool signed_map) {
  const Eigen::Index rows = in.rows(), cols = in.cols() / 2;
  const std::vector<int>& perm = p.perm();
  const std::vector<int>& sign = p.sign();
  out.resize(rows, cols);
  for (Eigen::Index c = 0; c < cols; ++c) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      const S mirrored = in(perm[i], cols + c);
      out(i, c) = S(0.5) * (in(i, c) + (signed_map && sign[i] < 0 ? -mirrored : mirrored));
    }
  }
}

template <typename S>
void averageWithMirrorBackward(MatrixX<S>& grad_in, const ConstMatrixRef<S>& grad_out,
                               const quadruped_symmetry::SignedPermutation& p, bool signed_map) {
  const Eigen::Index rows = grad_out.rows(), cols = grad_out.cols();
  const std::vector<int>& perm = p.perm();
  const std::vector<int>& sign = p.sign();
  grad_in.resize(rows, 2 * cols);
  grad_in.leftCols(cols) = S(0.5) * grad_out;
  // out(i) takes in(perm[i]) of the mirrored half: its gradient goes back there (P^T); perm is a
  // permutation, so every entry of the right half is written once.
  for (Eigen::Index c = 0; c < cols; ++c) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      const S g = S(0.5) * grad_out(i, c);
      grad_in(perm[i], cols + c) = signed_map && sign[i] < 0 ? -g : g;
    }
  }
}

template void appendMirrored<float>(MatrixX<float>&, const ConstMatrixRef<float>&,
                                    const quadruped_symmetry::SignedPermutation&);
template void appendMirrored<double>(MatrixX<double>&, const ConstMatrixRef<double>&,
                                     const quadruped_symmetry::SignedPermutation&);
template void averageWithMirror<float>(MatrixX<float>&, const MatrixX<float>&,
                                       const quadruped_symmetry::SignedPermutation&, bool);
template void averageWithMirror<double>(MatrixX<double>&, const MatrixX<double>&,
                                        const quadruped_symmetry::SignedPermutation&, bool);
template void averageWithMirrorBackward<float>(MatrixX<float>&, const ConstMatrixRef<float>&,
                                               const quadruped_symmetry::SignedPermutation&, bool);
template void averageWithMirrorBackward<double>(MatrixX<double>&, const ConstMatrixRef<double>&,
                                                const quadruped_symmetry::SignedPermutation&, bool);

}  // namespace quadruped_mpo
