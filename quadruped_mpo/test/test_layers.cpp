// Finite-difference checks of every layer's backward pass, of whole networks, and of the
// initialisation's statistics.
#include <gtest/gtest.h>

#include <random>

#include "finite_difference.h"
#include "network_gradient_checks.h"
#include "quadruped_mpo/core/critic.h"
#include "quadruped_mpo/core/gaussian_policy.h"
#include "quadruped_mpo/core/layers.h"
#include "quadruped_mpo/core/mlp.h"

namespace quadruped_mpo {
namespace {

using testing::criticGradientError;
using testing::numericalGradient;
using testing::policyGradientError;
using testing::probe;
using testing::relativeError;
using Md = Eigen::MatrixXd;
using Vd = Eigen::VectorXd;

constexpr double kTolerance = 1e-6;

using testing::randomMatrix;
using testing::repeatColumns;

TEST(Layers, LinearGradientsMatchFiniteDifferences) {
  Md w = randomMatrix(4, 3, 1), x = randomMatrix(3, 5, 2), r = randomMatrix(4, 5, 3);
  Vd b = randomMatrix(4, 1, 4);
  auto loss = [&]() {
    Md out;
    linearForward<double>(out, w, b, x);
    return probe(out, r);
  };
  Md gw = Md::Zero(4, 3), gx;
  Vd gb = Vd::Zero(4);
  linearBackward<double>(gw, gb, &gx, w, x, r);
  EXPECT_LT(relativeError(Eigen::Map<Vd>(gw.data(), gw.size()), numericalGradient(loss, w.data(), w.size())), kTolerance);
  EXPECT_LT(relativeError(gb, numericalGradient(loss, b.data(), b.size())), kTolerance);
  EXPECT_LT(relativeError(Eigen::Map<Vd>(gx.data(), gx.size()), numericalGradient(loss, x.data(), x.size())), kTolerance);
}

TEST(Layers, LinearBackwardAccumulatesParameterGradients) {
  Md w = randomMatrix(2, 3, 5), x = randomMatrix(3, 4, 6), r = randomMatrix(2, 4, 7);
  Md gw = Md::Constant(2, 3, 1.0);
  Vd gb = Vd::Constant(2, 2.0);
  linearBackward<double>(gw, gb, nullptr, w, x, r);
  EXPECT_NEAR((gw.array() - 1.0).matrix().sum(), (r * x.transpose()).sum(), 1e-12);
  EXPECT_NEAR((gb.array() - 2.0).sum(), r.sum(), 1e-12);
}

TEST(Layers, LayerNormGradientsMatchFiniteDifferences) {
  Md x = randomMatrix(6, 4, 8, -2.0, 2.0), r = randomMatrix(6, 4, 9);
  Vd gain = randomMatrix(6, 1, 10) + Vd::Ones(6), offset = randomMatrix(6, 1, 11);
  auto loss = [&]() {
    Md out, normalized;
    Vd inv;
    layerNormForward<double>(out, normalized, inv, gain, offset, x);
    return probe(out, r);
  };
  Md out, normalized, gx;
  Vd inv, gg = Vd::Zero(6), go = Vd::Zero(6);
  layerNormForward<double>(out, normalized, inv, gain, offset, x);
  layerNormBackward<double>(gx, gg, go, r, normalized, inv, gain);
  EXPECT_LT(relativeError(Eigen::Map<Vd>(gx.data(), gx.size()), numericalGradient(loss, x.data(), x.size())), kTolerance);
  EXPECT_LT(relativeError(gg, numericalGradient(loss, gain.data(), gain.size())), kTolerance);
  EXPECT_LT(relativeError(go, numericalGradient(loss, offset.data(), offset.size())), kTolerance);
}

TEST(Layers, LayerNormNormalizesEachColumn) {
  Md x = randomMatrix(8, 3, 12, -5.0, 5.0), out, normalized;
  Vd inv;
  layerNormForward<double>(out, normalized, inv, Vd::Ones(8), Vd::Zero(8), x);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(out.col(c).mean(), 0.0, 1e-12);
    // Biased variance of the normalized column is var / (var + eps), just under 1.
    const double var = (x.col(c).array() - x.col(c).mean()).square().mean();
    EXPECT_NEAR(out.col(c).squaredNorm() / 8, var / (var + kLayerNormEpsilon), 1e-12);
  }
}

TEST(Layers, FusedLayerNormTanhIsTheComposition) {
  Md x = randomMatrix(7, 5, 30, -3.0, 3.0);
  Vd gain = randomMatrix(7, 1, 31) + Vd::Ones(7), offset = randomMatrix(7, 1, 32);
  Md ln, normalized, separate, fused, fused_normalized;
  Vd inv, fused_inv;
  layerNormForward<double>(ln, normalized, inv, gain, offset, x);
  tanhForward<double>(separate, ln);
  layerNormTanhForward<double>(fused, fused_normalized, fused_inv, gain, offset, x);
  EXPECT_LT((fused - separate).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((fused_normalized - normalized).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((fused_inv - inv).cwiseAbs().maxCoeff(), 1e-15);
  // In place, as the networks use it.
  layerNormTanhForward<double>(x, fused_normalized, fused_inv, gain, offset, x);
  EXPECT_LT((x - separate).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Layers, TanhAndEluGradientsMatchFiniteDifferences) {
  Md x = randomMatrix(5, 4, 13, -3.0, 3.0), r = randomMatrix(5, 4, 14);
  for (bool elu : {false, true}) {
    auto forward = [&](Md& out) {
      if (elu) {
        eluForward<double>(out, x);
      } else {
        tanhForward<double>(out, x);
      }
    };
    auto loss = [&]() {
      Md out;
      forward(out);
      return probe(out, r);
    };
    Md out, gx;
    forward(out);
    if (elu) {
      eluBackward<double>(gx, r, out);
    } else {
      tanhBackward<double>(gx, r, out);
    }
    EXPECT_LT(relativeError(Eigen::Map<Vd>(gx.data(), gx.size()), numericalGradient(loss, x.data(), x.size())),
              kTolerance)
        << (elu ? "elu" : "tanh");
  }
}

TEST(Layers, EluIsIdentityAbovePositiveAndExpm1Below) {
  Md x(1, 4);
  x << -2.0, -1e-3, 0.0, 1.5;
  Md out;
  eluForward<double>(out, x);
  EXPECT_NEAR(out(0), std::expm1(-2.0), 1e-15);
  EXPECT_NEAR(out(1), std::expm1(-1e-3), 1e-15);
  EXPECT_EQ(out(2), 0.0);
  EXPECT_EQ(out(3), 1.5);
}

TEST(Layers, SoftplusIsStableAndSigmoidIsItsDerivative) {
  EXPECT_DOUBLE_EQ(softplus(1000.0), 1000.0);
  EXPECT_NEAR(softplus(-50.0), std::exp(-50.0), 1e-30);
  EXPECT_NEAR(softplus(0.0), std::log(2.0), 1e-15);
  EXPECT_EQ(softplus(1000.0f), 1000.0f);
  for (double x : {-30.0, -2.0, 0.0, 0.5, 40.0}) {
    EXPECT_NEAR(sigmoid(x), (softplus(x + 1e-6) - softplus(x - 1e-6)) / 2e-6, 1e-8) << x;
  }
}

// Every parameter's gradient and the input's against finite differences, with the first layer's
// LayerNorm alone and with one in every hidden layer (whose gains and offsets are checked too).
TEST(Mlp, ParameterAndInputGradientsMatchFiniteDifferences) {
  for (const bool hidden_layer_norm : {false, true}) {
    Mlp<double> mlp(5, {7, 6, 4}, 3, hidden_layer_norm);
    EXPECT_EQ(mlp.hiddenLayerNorm(), hidden_layer_norm);
    // The hidden LayerNorms (of 6 and 4) add a gain and an offset each.
    EXPECT_EQ(mlp.numParameters(), 7 * 5 + 7 + 2 * 7 + 6 * 7 + 6 + 4 * 6 + 4 + 3 * 4 + 3 + (hidden_layer_norm ? 20 : 0));
    std::mt19937_64 rng(3);
    mlp.initialize(rng, 0.333, 0.5);
    // Non-trivial LayerNorm parameters and biases so every gradient is exercised.
    mlp.parameters() += 0.1 * randomMatrix(static_cast<int>(mlp.numParameters()), 1, 15);
    Md x = randomMatrix(5, 6, 16, -2.0, 2.0), r = randomMatrix(3, 6, 17);
    Mlp<double>::Workspace ws;
    auto loss = [&]() { return probe(mlp.forward(ws, x), r); };
    loss();
    Vd grad = Vd::Zero(mlp.numParameters());
    Md gx;
    mlp.backward(grad, &gx, ws, x, r);
    EXPECT_LT(relativeError(grad, numericalGradient(loss, mlp.parameters().data(), mlp.numParameters())), kTolerance)
        << "hidden_layer_norm " << hidden_layer_norm;
    loss();
    EXPECT_LT(relativeError(Eigen::Map<Vd>(gx.data(), gx.size()), numericalGradient(loss, x.data(), x.size())), kTolerance)
        << "hidden_layer_norm " << hidden_layer_norm;
  }
}

// The hidden LayerNorm's forward written out: h1 = elu(LayerNorm(W1 h0 + b1)) with gain 1 and offset
// 0 after initialize(); the critic built with it has a gain of one in every LayerNorm.
TEST(Mlp, HiddenLayerNormForwardIsTheDefinition) {
  Mlp<double> mlp(3, {4, 5}, 2, true);
  std::mt19937_64 rng(14);
  mlp.initialize(rng, 0.333, 1.0);
  Md x = randomMatrix(3, 2, 38);
  Mlp<double>::Workspace ws;
  const Md out = mlp.forward(ws, x);
  const Vd& p = mlp.parameters();
  auto layerNorm = [](Md h) {
    for (int c = 0; c < h.cols(); ++c) {
      const double mean = h.col(c).mean();
      const double var = (h.col(c).array() - mean).square().mean();
      h.col(c) = (h.col(c).array() - mean) / std::sqrt(var + kLayerNormEpsilon);
    }
    return h;
  };
  Md h0 = mlp.weight(p, 0) * x;
  h0.colwise() += Vd(mlp.bias(p, 0));
  h0 = layerNorm(h0).array().tanh();
  Md h1 = mlp.weight(p, 1) * h0;
  h1.colwise() += Vd(mlp.bias(p, 1));
  h1 = layerNorm(h1).unaryExpr([](double v) { return v > 0 ? v : std::expm1(v); });
  Md y = mlp.weight(p, 2) * h1;
  y.colwise() += Vd(mlp.bias(p, 2));
  EXPECT_LT((out - y).cwiseAbs().maxCoeff(), 1e-12);
  Critic<double> critic(4, 2, {6, 5}, true);
  critic.network().initialize(rng, 0.333, 0.5);
  Md s = randomMatrix(4, 5, 39), a = randomMatrix(2, 5, 40, -0.9, 0.9), r = randomMatrix(1, 5, 41);
  Critic<double>::Workspace critic_ws;
  EXPECT_LT(criticGradientError(critic, critic_ws, s, a, r), kTolerance);
  // The E-step's sampled pass (the first layer built per state) goes through the same LayerNorms.
  Md repeated(4, 10), actions = randomMatrix(2, 10, 42, -0.9, 0.9);
  for (int j = 0; j < 5; ++j) repeated.col(2 * j) = repeated.col(2 * j + 1) = s.col(j);
  const Md direct = critic.forward(critic_ws, repeated, actions);
  EXPECT_LT((critic.forwardSampled(critic_ws, s, actions, 2) - direct).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Mlp, ForwardIsTheLayersInSequence) {
  Mlp<double> mlp(3, {4, 5}, 2);
  std::mt19937_64 rng(4);
  mlp.initialize(rng, 0.333, 1.0);
  Md x = randomMatrix(3, 2, 18);
  Mlp<double>::Workspace ws;
  const Md out = mlp.forward(ws, x);
  const Vd& p = mlp.parameters();
  // Written out directly from the definition.
  Md h0 = mlp.weight(p, 0) * x;
  h0.colwise() += Vd(mlp.bias(p, 0));
  for (int c = 0; c < 2; ++c) {
    const double mean = h0.col(c).mean();
    const double var = (h0.col(c).array() - mean).square().mean();
    h0.col(c) = ((h0.col(c).array() - mean) / std::sqrt(var + kLayerNormEpsilon)).tanh();
  }
  Md h1 = mlp.weight(p, 1) * h0;
  h1.colwise() += Vd(mlp.bias(p, 1));
  h1 = h1.unaryExpr([](double v) { return v > 0 ? v : std::expm1(v); });
  Md y = mlp.weight(p, 2) * h1;
  y.colwise() += Vd(mlp.bias(p, 2));
  EXPECT_LT((out - y).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Mlp, InitialisationFollowsVarianceScaling) {
  Mlp<float> mlp(100, {400, 300}, 50);
  std::mt19937_64 rng(5);
  mlp.initialize(rng, 0.333f, 1e-4f);
  const Eigen::VectorXf& p = mlp.parameters();
  // Hidden layers: variance 0.333 / fan_out; output: 1e-4 / fan_in; biases zero, gain one.
  const double expected[] = {0.333 / 400, 0.333 / 300, 1e-4 / 300};
  for (int l = 0; l < 3; ++l) {
    const Eigen::MatrixXf w = mlp.weight(p, l);
    const double var = w.cast<double>().squaredNorm() / w.size();
    EXPECT_NEAR(var / expected[l], 1.0, 0.05) << "layer " << l;
    EXPECT_LE(w.cwiseAbs().maxCoeff(), std::sqrt(3 * expected[l]) * 1.0001) << "layer " << l;
    EXPECT_EQ(mlp.bias(p, l).cwiseAbs().maxCoeff(), 0.0f);
  }
  EXPECT_EQ(mlp.gain(p).minCoeff(), 1.0f);
  EXPECT_EQ(mlp.offset(p).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_THROW(Mlp<float>(3, {}, 2), std::invalid_argument);
  EXPECT_THROW(Mlp<float>(3, {4, 0}, 2), std::invalid_argument);
}

TEST(GaussianPolicy, GradientsMatchFiniteDifferencesAndStddevStartsAtInit) {
  GaussianPolicy<double> policy(4, {6, 5}, 3, 0.7, 1e-6);
  std::mt19937_64 rng(6);
  policy.network().initialize(rng, 0.333, 0.5);
  Md x = randomMatrix(4, 5, 19), rm = randomMatrix(3, 5, 20), rs = randomMatrix(3, 5, 21);
  GaussianPolicy<double>::Workspace ws;
  EXPECT_LT(policyGradientError(policy, ws, x, rm, rs), kTolerance);
  // A zero output layer gives the initial stddev exactly.
  auto w_out = policy.network().weight(policy.network().parameters(), 2);
  w_out.setZero();
  policy.forward(ws, x);
  EXPECT_NEAR(ws.stddev.maxCoeff(), 0.7 + 1e-6, 1e-12);
  EXPECT_NEAR(ws.stddev.minCoeff(), 0.7 + 1e-6, 1e-12);
  EXPECT_EQ(ws.mean.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Critic, GradientsMatchFiniteDifferencesAndActionsAreClipped) {
  Critic<double> critic(4, 2, {6, 5});
  std::mt19937_64 rng(7);
  critic.network().initialize(rng, 0.333, 0.5);
  Md s = randomMatrix(4, 5, 22), a = randomMatrix(2, 5, 23, -0.9, 0.9), r = randomMatrix(1, 5, 24);
  Critic<double>::Workspace ws;
  EXPECT_LT(criticGradientError(critic, ws, s, a, r), kTolerance);
  // Actions beyond [-1, 1] count as the bound.
  Md wide = a * 3.0;
  const Md q_wide = critic.forward(ws, s, wide);
  const Md q_clipped = critic.forward(ws, s, wide.cwiseMax(-1.0).cwiseMin(1.0));
  EXPECT_EQ((q_wide - q_clipped).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Critic, SampledForwardEqualsForwardOnRepeatedStates) {
  Critic<float> critic(5, 3, {16, 8});
  std::mt19937_64 rng(8);
  critic.network().initialize(rng, 0.333f, 1.0f);
  const int states = 4, samples = 3;
  Eigen::MatrixXf s = randomMatrix(5, states, 25).cast<float>();
  Eigen::MatrixXf a = randomMatrix(3, states * samples, 26, -1.5, 1.5).cast<float>();
  const Eigen::MatrixXf repeated = repeatColumns(s, samples);
  Critic<float>::Workspace ws;
  const Eigen::MatrixXf direct = critic.forward(ws, repeated, a);
  const Eigen::MatrixXf sampled = critic.forwardSampled(ws, s, a, samples);
  ASSERT_EQ(sampled.cols(), states * samples);
  EXPECT_LT((direct - sampled).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_THROW(critic.forwardSampled(ws, s, a, samples + 1), std::invalid_argument);
}

}  // namespace
}  // namespace quadruped_mpo
