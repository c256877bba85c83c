// The matrix types of the learner's math, templated on the scalar so that the finite-difference
// tests run the same code in double. Batches hold one sample per column.
#pragma once

#include <Eigen/Core>

namespace quadruped_mpo {

template <typename S>
using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using RowVectorX = Eigen::Matrix<S, 1, Eigen::Dynamic>;

// Read-only views that take matrices, column blocks and maps of flat parameter vectors unchanged.
template <typename S>
using ConstMatrixRef = Eigen::Ref<const MatrixX<S>>;
template <typename S>
using ConstVectorRef = Eigen::Ref<const VectorX<S>>;
template <typename S>
using MatrixRef = Eigen::Ref<MatrixX<S>>;
template <typename S>
using VectorRef = Eigen::Ref<VectorX<S>>;

}  // namespace quadruped_mpo
