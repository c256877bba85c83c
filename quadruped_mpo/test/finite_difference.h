// Central finite differences for the gradient checks (double precision, so the tolerance can be tight).
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

namespace quadruped_mpo {
namespace testing {

// d f / d x at x by central differences with step h, every entry of x in turn.
inline Eigen::VectorXd numericalGradient(const std::function<double()>& f, double* x, Eigen::Index n,
                                         double h = 1e-6) {
  Eigen::VectorXd grad(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double saved = x[i];
    x[i] = saved + h;
    const double up = f();
    x[i] = saved - h;
    const double down = f();
    x[i] = saved;
    grad(i) = (up - down) / (2 * h);
  }
  return grad;
}

// A matrix of uniform entries in [lo, hi) with a fixed seed.
inline Eigen::MatrixXd randomMatrix(int rows, int cols, unsigned seed, double lo = -1.0, double hi = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
  return m;
}

// Each column of states repeated samples times in place, state-major: the direct pass's input
// that the critic's forwardSampled computes once per state.
inline Eigen::MatrixXf repeatColumns(const Eigen::MatrixXf& states, int samples) {
  Eigen::MatrixXf repeated(states.rows(), states.cols() * samples);
  for (Eigen::Index j = 0; j < states.cols(); ++j) repeated.middleCols(j * samples, samples).colwise() = states.col(j);
  return repeated;
}

// Largest entrywise error relative to the larger of the gradient's scale and 1.
inline double relativeError(const Eigen::VectorXd& analytic, const Eigen::VectorXd& numeric) {
  const double scale = std::max({1.0, analytic.cwiseAbs().maxCoeff(), numeric.cwiseAbs().maxCoeff()});
  return (analytic - numeric).cwiseAbs().maxCoeff() / scale;
}

}  // namespace testing
}  // namespace quadruped_mpo
