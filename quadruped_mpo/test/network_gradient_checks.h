// Finite-difference checks of whole networks, shared by the plain and the symmetrised ones: the
// probe loss and the relative error of the policy's and the critic's backward passes.
#pragma once

#include <Eigen/Core>

#include "finite_difference.h"
#include "quadruped_mpo/core/critic.h"
#include "quadruped_mpo/core/gaussian_policy.h"

namespace quadruped_mpo {
namespace testing {

// The probe loss sum(probe .* out): its gradient w.r.t. out is probe.
inline double probe(const Eigen::MatrixXd& out, const Eigen::MatrixXd& weights) {
  return (out.array() * weights.array()).sum();
}

// Relative error of the policy's parameter gradient of probe(mean, rm) + probe(stddev, rs) at x
// against central differences. ws holds the last forward pass afterwards.
inline double policyGradientError(GaussianPolicy<double>& policy, GaussianPolicy<double>::Workspace& ws,
                                  const Eigen::MatrixXd& x, const Eigen::MatrixXd& rm, const Eigen::MatrixXd& rs) {
  auto loss = [&]() {
    policy.forward(ws, x);
    return probe(ws.mean, rm) + probe(ws.stddev, rs);
  };
  loss();
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(policy.network().numParameters());
  policy.backward(grad, ws, x, rm, rs);
  Eigen::VectorXd& p = policy.network().parameters();
  return relativeError(grad, numericalGradient(loss, p.data(), p.size()));
}

// The same for the critic's gradient of probe(Q(s, a), r).
inline double criticGradientError(Critic<double>& critic, Critic<double>::Workspace& ws, const Eigen::MatrixXd& s,
                                  const Eigen::MatrixXd& a, const Eigen::MatrixXd& r) {
  auto loss = [&]() { return probe(critic.forward(ws, s, a), r); };
  loss();
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(critic.network().numParameters());
  critic.backward(grad, ws, r);
  Eigen::VectorXd& p = critic.network().parameters();
  return relativeError(grad, numericalGradient(loss, p.data(), p.size()));
}

}  // namespace testing
}  // namespace quadruped_mpo
