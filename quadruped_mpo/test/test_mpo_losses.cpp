// The MPO losses against direct computations on small inputs, their gradients against finite
// differences (in double), and the temperature dual driving the E-step KL to its bound.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "finite_difference.h"
#include "quadruped_mpo/core/critic.h"
#include "quadruped_mpo/core/gaussian_policy.h"
#include "quadruped_mpo/core/mpo_losses.h"

namespace quadruped_mpo {
namespace {

using testing::numericalGradient;
using testing::relativeError;
using Md = Eigen::MatrixXd;
using Vd = Eigen::VectorXd;

using testing::randomMatrix;

Vd flat(const Md& m) { return Eigen::Map<const Vd>(m.data(), m.size()); }

double logNormal(double x, double mu, double sigma) {
  return -0.5 * std::pow((x - mu) / sigma, 2) - std::log(sigma) - 0.5 * std::log(2 * M_PI);
}

TEST(Duals, SoftplusMappingAndDerivative) {
  EXPECT_NEAR(dualValue(10.0), std::log1p(std::exp(10.0)) + 1e-8, 1e-12);
  EXPECT_NEAR(dualValue(1000.0f), 1000.0f, 1e-3f);
  EXPECT_NEAR(dualValue(-18.0), std::log1p(std::exp(-18.0)) + 1e-8, 1e-15);
  EXPECT_NEAR(dualDerivative(0.3), (dualValue(0.3 + 1e-6) - dualValue(0.3 - 1e-6)) / 2e-6, 1e-8);
}

TEST(CriticLoss, ExpectedSarsaTargetsAndHalfSquaredError) {
  Md q_samples(3, 2);
  q_samples << 1, 4, 2, 5, 3, 9;
  Vd reward(2), discount(2), targets;
  reward << 0.5, -1;
  discount << 0.9, 0;
  expectedSarsaTargets<double>(targets, reward, discount, q_samples);
  EXPECT_DOUBLE_EQ(targets(0), 0.5 + 0.9 * 2.0);
  EXPECT_DOUBLE_EQ(targets(1), -1.0);
  Md q(1, 2), grad;
  q << 1.0, 2.0;
  const double loss = criticLoss<double>(grad, q, targets);
  EXPECT_DOUBLE_EQ(loss, 0.5 * (std::pow(1.0 - 2.3, 2) + std::pow(2.0 + 1.0, 2)) / 2);
  auto f = [&]() {
    Md g;
    return criticLoss<double>(g, q, targets);
  };
  EXPECT_LT(relativeError(flat(grad), numericalGradient(f, q.data(), q.size())), 1e-8);
}

TEST(CriticLoss, GradientWithRespectToCriticParameters) {
  Critic<double> critic(3, 2, {8, 6});
  std::mt19937_64 rng(1);
  critic.network().initialize(rng, 0.333, 1.0);
  const Md s = randomMatrix(3, 7, 2), a = randomMatrix(2, 7, 3, -1.5, 1.5);
  const Vd y = flat(randomMatrix(7, 1, 4));
  Critic<double>::Workspace ws;
  auto f = [&]() {
    Md g;
    return criticLoss<double>(g, critic.forward(ws, s, a), y);
  };
  Md grad_q;
  criticLoss<double>(grad_q, critic.forward(ws, s, a), y);
  Vd grad = Vd::Zero(critic.network().numParameters());
  critic.backward(grad, ws, grad_q);
  Vd& p = critic.network().parameters();
  EXPECT_LT(relativeError(grad, numericalGradient(f, p.data(), p.size())), 1e-6);
}

TEST(EStep, WeightsDualAndKlMatchDirectComputation) {
  const Md q = randomMatrix(4, 3, 5, -3.0, 3.0);
  const double eta = 0.7, eps = 0.1;
  Md w;
  const EStepResult<double> r = eStep<double>(w, q, eta, eps);
  double lse_sum = 0, kl_sum = 0;
  for (int j = 0; j < 3; ++j) {
    double z = 0;
    for (int i = 0; i < 4; ++i) z += std::exp(q(i, j) / eta);
    lse_sum += std::log(z);
    for (int i = 0; i < 4; ++i) {
      const double wij = std::exp(q(i, j) / eta) / z;
      EXPECT_NEAR(w(i, j), wij, 1e-14);
      kl_sum += wij * std::log(4 * wij);
    }
  }
  EXPECT_NEAR(r.temperature_loss, eta * (eps + lse_sum / 3 - std::log(4.0)), 1e-12);
  EXPECT_NEAR(r.kl, kl_sum / 3, 1e-12);
  double eta_var = eta;
  auto f = [&]() {
    Md ww;
    return eStep<double>(ww, q, eta_var, eps).temperature_loss;
  };
  EXPECT_NEAR(r.temperature_gradient, numericalGradient(f, &eta_var, 1)(0), 1e-7);
}

TEST(EStep, StableForLargeValuesAndTinyTemperature) {
  Md q(3, 1);
  q << 1e4, 1e4 - 1, -1e4;
  Eigen::MatrixXf w;
  const EStepResult<float> r = eStep<float>(w, q.cast<float>(), 1e-3f, 0.1f);
  EXPECT_TRUE(std::isfinite(r.temperature_loss));
  EXPECT_TRUE(std::isfinite(r.kl));
  EXPECT_NEAR(w(0), 1.0f, 1e-6f);
  EXPECT_NEAR(r.kl, std::log(3.0f), 1e-5f);
}

TEST(EStep, TemperatureDualAloneDrivesKlToEpsilon) {
  // Fixed Q values: minimising the dual over the raw temperature (as the learner does, through
  // softplus, by Adam-free gradient steps here) makes KL(q || uniform) equal epsilon.
  const Md q = randomMatrix(20, 64, 6, -5.0, 5.0);
  const double eps = 0.1;
  double raw = 1.0;
  Md w;
  EStepResult<double> r;
  for (int step = 0; step < 5000; ++step) {
    r = eStep<double>(w, q, dualValue(raw), eps);
    raw -= 0.5 * r.temperature_gradient * dualDerivative(raw);
  }
  EXPECT_NEAR(r.temperature_gradient, 0.0, 1e-6);
  EXPECT_NEAR(r.kl, eps, 1e-4);
  // Far from the optimum the KL is elsewhere: the test can fail.
  EXPECT_GT(std::abs(eStep<double>(w, q, 100.0, eps).kl - eps), 0.05);
}

TEST(ActionPenalty, CostsAreMinusTheDistanceOutsideTheBox) {
  Md a(2, 4);  // two states, two samples each, state-major
  a << 0.5, 1.5, -3.0, 0.0,  //
      -0.2, -1.0, 2.0, 1.1;
  Md c;
  actionPenaltyCosts<double>(c, a, 2);
  ASSERT_EQ(c.rows(), 2);
  ASSERT_EQ(c.cols(), 2);
  EXPECT_DOUBLE_EQ(c(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(c(1, 0), -0.5);
  EXPECT_NEAR(c(0, 1), -std::sqrt(4.0 + 1.0), 1e-15);
  EXPECT_NEAR(c(1, 1), -0.1, 1e-15);
  EXPECT_THROW(actionPenaltyCosts<double>(c, a, 3), std::invalid_argument);
}

struct MStepInputs {
  int dims = 3, batch = 4, n = 5;
  Md mean, stddev, target_mean, target_stddev, actions, weights;
  Vd alpha_mean, alpha_stddev;
  MStepInputs() {
    mean = randomMatrix(dims, batch, 7);
    stddev = randomMatrix(dims, batch, 8, 0.3, 1.2);
    target_mean = mean + 0.2 * randomMatrix(dims, batch, 9);
    target_stddev = randomMatrix(dims, batch, 10, 0.3, 1.2);
    actions = randomMatrix(dims, batch * n, 11, -2.0, 2.0);
    weights = randomMatrix(n, batch, 12, 0.0, 1.0);
    alpha_mean = flat(randomMatrix(dims, 1, 13, 0.5, 3.0));
    alpha_stddev = flat(randomMatrix(dims, 1, 14, 0.5, 3.0));
  }
  MStepResult<double> run(Md& gm, Md& gs) const {
    return mStep<double>(gm, gs, mean, stddev, target_mean, target_stddev, actions, weights, alpha_mean, alpha_stddev,
                         0.01, 1e-4);
  }
};

TEST(MStep, LossesAndKlsMatchDirectComputation) {
  MStepInputs in;
  Md gm, gs;
  const MStepResult<double> r = in.run(gm, gs);
  double lp = 0;
  Vd kl_m = Vd::Zero(in.dims), kl_s = Vd::Zero(in.dims);
  for (int j = 0; j < in.batch; ++j) {
    for (int i = 0; i < in.n; ++i) {
      for (int d = 0; d < in.dims; ++d) {
        const double a = in.actions(d, j * in.n + i);
        lp += in.weights(i, j) * (logNormal(a, in.mean(d, j), in.target_stddev(d, j)) +
                                  logNormal(a, in.target_mean(d, j), in.stddev(d, j)));
      }
    }
    for (int d = 0; d < in.dims; ++d) {
      const double mt = in.target_mean(d, j), st = in.target_stddev(d, j), m = in.mean(d, j), s = in.stddev(d, j);
      // KL(N(mt, st) || N(m, st)) and KL(N(mt, st) || N(mt, s)), the textbook formula.
      auto kl = [](double m1, double s1, double m2, double s2) {
        return std::log(s2 / s1) + (s1 * s1 + (m1 - m2) * (m1 - m2)) / (2 * s2 * s2) - 0.5;
      };
      kl_m(d) += kl(mt, st, m, st) / in.batch;
      kl_s(d) += kl(mt, st, mt, s) / in.batch;
    }
  }
  EXPECT_NEAR(r.policy_loss, -lp / in.batch, 1e-12);
  EXPECT_LT((r.kl_mean - kl_m).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.kl_stddev - kl_s).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(r.kl_loss, in.alpha_mean.dot(kl_m) + in.alpha_stddev.dot(kl_s), 1e-12);
  EXPECT_LT((r.alpha_mean_gradient - (0.01 - kl_m.array()).matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.alpha_stddev_gradient - (1e-4 - kl_s.array()).matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(r.alpha_loss, in.alpha_mean.dot(r.alpha_mean_gradient) + in.alpha_stddev.dot(r.alpha_stddev_gradient),
              1e-12);
}

TEST(MStep, GradientsWithRespectToMeanStddevAndAlphas) {
  MStepInputs in;
  Md gm, gs;
  const MStepResult<double> r = in.run(gm, gs);
  auto total = [&]() {
    Md a, b;
    const MStepResult<double> x = in.run(a, b);
    return x.policy_loss + x.kl_loss;
  };
  EXPECT_LT(relativeError(flat(gm), numericalGradient(total, in.mean.data(), in.mean.size())), 1e-7);
  EXPECT_LT(relativeError(flat(gs), numericalGradient(total, in.stddev.data(), in.stddev.size())), 1e-7);
  auto alpha_loss = [&]() {
    Md a, b;
    return in.run(a, b).alpha_loss;
  };
  // The alpha loss is linear in the alphas, with the KLs held fixed: the gradient is eps - KL.
  EXPECT_LT(relativeError(r.alpha_mean_gradient, numericalGradient(alpha_loss, in.alpha_mean.data(), in.dims)), 1e-8);
  EXPECT_LT(relativeError(r.alpha_stddev_gradient, numericalGradient(alpha_loss, in.alpha_stddev.data(), in.dims)),
            1e-8);
}

TEST(MStep, GradientWithRespectToPolicyParameters) {
  // The whole policy path: network -> mean/stddev -> decoupled M-step loss + KL penalty.
  const int obs = 4, dims = 2, batch = 3, n = 4;
  GaussianPolicy<double> policy(obs, {8, 6}, dims, 0.7, 1e-6);
  std::mt19937_64 rng(2);
  policy.network().initialize(rng, 0.333, 0.3);
  const Md states = randomMatrix(obs, batch, 15);
  GaussianPolicy<double>::Workspace target_ws, ws;
  GaussianPolicy<double> target = policy;
  target.network().parameters() += 0.05 * randomMatrix(static_cast<int>(policy.network().numParameters()), 1, 16);
  target.forward(target_ws, states);
  const Md actions = randomMatrix(dims, batch * n, 17, -1.5, 1.5), weights = randomMatrix(n, batch, 18, 0.0, 1.0);
  const Vd am = Vd::Constant(dims, 2.0), as = Vd::Constant(dims, 5.0);
  auto total = [&]() {
    policy.forward(ws, states);
    Md gm, gs;
    const MStepResult<double> r = mStep<double>(gm, gs, ws.mean, ws.stddev, target_ws.mean, target_ws.stddev,
                                                actions, weights, am, as, 0.01, 1e-4);
    return r.policy_loss + r.kl_loss;
  };
  policy.forward(ws, states);
  Md gm, gs;
  mStep<double>(gm, gs, ws.mean, ws.stddev, target_ws.mean, target_ws.stddev, actions, weights, am, as, 0.01, 1e-4);
  Vd grad = Vd::Zero(policy.network().numParameters());
  policy.backward(grad, ws, states, gm, gs);
  Vd& p = policy.network().parameters();
  EXPECT_LT(relativeError(grad, numericalGradient(total, p.data(), p.size())), 1e-6);
}

TEST(MStep, ShapeMismatchIsRefused) {
  MStepInputs in;
  Md gm, gs;
  in.weights = in.weights.topRows(4).eval();  // eval: a block of itself would be read after the resize frees it
  EXPECT_THROW(in.run(gm, gs), std::invalid_argument);
}

}  // namespace
}  // namespace quadruped_mpo
