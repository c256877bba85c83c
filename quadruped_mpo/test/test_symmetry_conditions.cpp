// The two conditions beyond the paper: the mirror penalty (mirror_loss.h) and the
// symmetrised networks (equivariant_networks.h). Their gradients against finite differences, the
// symmetry that the equivariant networks promise (exact up to float rounding, where the plain
// networks are far from it), and each in the learner: it runs, and it does what it is for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "finite_difference.h"
#include "network_gradient_checks.h"
#include "quadruped_mpo/core/equivariant_networks.h"
#include "quadruped_mpo/core/mirror_augmentation.h"
#include "quadruped_mpo/core/mirror_loss.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "toy_tasks.h"

namespace quadruped_mpo {
namespace {

using quadruped_symmetry::SignedPermutation;
using testing::criticGradientError;
using testing::numericalGradient;
using testing::policyGradientError;
using testing::probe;
using testing::randomMatrix;
using testing::relativeError;
using Md = Eigen::MatrixXd;
using Vd = Eigen::VectorXd;

constexpr double kTolerance = 1e-6;

// A random signed involution of size n (pairs swapped, a pair sharing its sign; fixed points with
// either sign), as the quadruped's mirrors are.
SignedPermutation randomInvolution(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<int> order(n), perm(n), sign(n);
  for (int i = 0; i < n; ++i) order[i] = perm[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  for (int k = 0; k + 1 < n - n / 4; k += 2) std::swap(perm[order[k]], perm[order[k + 1]]);
  for (int i = 0; i < n; ++i) sign[i] = (rng() & 1) ? 1 : -1;
  for (int i = 0; i < n; ++i) sign[perm[i]] = sign[std::min(i, perm[i])];
  const SignedPermutation p(perm, sign);
  EXPECT_TRUE(p.isInvolution());
  return p;
}

// The quadruped's sizes with stand-in mirrors.
MpoMirror quadrupedSizedMirror() { return MpoMirror{randomInvolution(78, 1), randomInvolution(12, 2)}; }

// mean_j ||mu(M_s s_j) - M_a mu(s_j)|| and the stddev's, by its definition (one state at a time).
std::pair<double, double> mirrorErrors(const GaussianPolicy<float>& policy, const MpoMirror& mirror,
                                       const Eigen::MatrixXf& states) {
  double mean_error = 0, stddev_error = 0;
  const SignedPermutation unsigned_action(mirror.action.perm(), std::vector<int>(mirror.action.size(), 1));
  for (Eigen::Index j = 0; j < states.cols(); ++j) {
    GaussianPolicy<float>::Workspace at_s, at_mirror;
    const Eigen::VectorXf s = states.col(j);
    policy.forward(at_s, s);
    policy.forward(at_mirror, mirror.observation.apply(s));
    mean_error += (Eigen::VectorXf(at_mirror.mean.col(0)) - mirror.action.apply(Eigen::VectorXf(at_s.mean.col(0)))).norm();
    stddev_error +=
        (Eigen::VectorXf(at_mirror.stddev.col(0)) - unsigned_action.apply(Eigen::VectorXf(at_s.stddev.col(0)))).norm();
  }
  return {mean_error / states.cols(), stddev_error / states.cols()};
}

TEST(MirrorLoss, PenaltyAndGradientsMatchTheirDefinitionAndFiniteDifferences) {
  const SignedPermutation action = randomInvolution(5, 3);
  Md mean = randomMatrix(5, 4, 4), mirrored = randomMatrix(5, 4, 5);
  const double weight = 0.7;
  Md grad_mean = Md::Zero(5, 4), grad_mirrored;
  const double loss = mirrorLoss<double>(grad_mean, grad_mirrored, mean, mirrored, action, weight);
  double direct = 0;
  for (int j = 0; j < 4; ++j) direct += (Vd(mirrored.col(j)) - action.apply(Vd(mean.col(j)))).squaredNorm();
  EXPECT_NEAR(loss, weight * direct / 4, 1e-12);
  auto f = [&]() {
    Md g = Md::Zero(5, 4), gm;
    return mirrorLoss<double>(g, gm, mean, mirrored, action, weight);
  };
  EXPECT_LT(relativeError(Eigen::Map<Vd>(grad_mean.data(), grad_mean.size()),
                          numericalGradient(f, mean.data(), mean.size())),
            kTolerance);
  EXPECT_LT(relativeError(Eigen::Map<Vd>(grad_mirrored.data(), grad_mirrored.size()),
                          numericalGradient(f, mirrored.data(), mirrored.size())),
            kTolerance);
  // grad_mean is accumulated onto, not overwritten.
  Md offset = Md::Constant(5, 4, 2.0), unused;
  mirrorLoss<double>(offset, unused, mean, mirrored, action, weight);
  EXPECT_LT((offset - Md::Constant(5, 4, 2.0) - grad_mean).cwiseAbs().maxCoeff(), 1e-15);
  // A symmetric pair costs nothing.
  Md symmetric(5, 4);
  for (int j = 0; j < 4; ++j) symmetric.col(j) = action.apply(Vd(mean.col(j)));
  Md g = Md::Zero(5, 4), gm;
  EXPECT_EQ(mirrorLoss<double>(g, gm, mean, symmetric, action, weight), 0.0);
}

// The penalty as the learner adds it to the M-step: through both passes of the policy into its
// parameters, beside the M-step's own gradient.
TEST(MirrorLoss, ParameterGradientMatchesFiniteDifferences) {
  const MpoMirror mirror{randomInvolution(4, 6), randomInvolution(3, 7)};
  GaussianPolicy<double> policy(4, {6, 5}, 3, 0.7, 1e-6);
  std::mt19937_64 rng(8);
  policy.network().initialize(rng, 0.333, 0.5);
  const Md s = randomMatrix(4, 5, 9), rm = randomMatrix(3, 5, 10), rs = randomMatrix(3, 5, 11);
  const MirrorLoss loss(true, 2.5f, mirror, 4, 3);
  GaussianPolicy<double>::Workspace ws;
  MirrorLoss::Workspace<double> mws;
  // probe(mean) + probe(stddev) stands for the M-step's loss; the penalty comes on top.
  auto total = [&]() {
    policy.forward(ws, s);
    Md grad_mean = rm;
    Vd unused = Vd::Zero(policy.network().numParameters());
    return probe(ws.mean, rm) + probe(ws.stddev, rs) + loss.accumulate<double>(unused, grad_mean, mws, policy, s, ws.mean);
  };
  policy.forward(ws, s);
  Md grad_mean = rm;
  Vd grad = Vd::Zero(policy.network().numParameters());
  const double penalty = loss.accumulate<double>(grad, grad_mean, mws, policy, s, ws.mean);
  EXPECT_GT(penalty, 0.0);
  policy.backward(grad, ws, s, grad_mean, rs);
  Vd& p = policy.network().parameters();
  EXPECT_LT(relativeError(grad, numericalGradient(total, p.data(), p.size())), kTolerance);
  // Disabled: no penalty, nothing touched.
  const MirrorLoss off;
  Vd untouched = Vd::Zero(p.size());
  Md grad_mean_off = rm;
  EXPECT_EQ(off.accumulate<double>(untouched, grad_mean_off, mws, policy, s, ws.mean), 0.0);
  EXPECT_EQ(untouched.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(grad_mean_off == rm);
  EXPECT_THROW(MirrorLoss(true, 1.0f, std::nullopt, 4, 3), std::invalid_argument);
  EXPECT_THROW(MirrorLoss(true, 1.0f, mirror, 5, 3), std::invalid_argument);
}

TEST(EquivariantNetworks, PolicyGradientsMatchFiniteDifferences) {
  GaussianPolicy<double> policy(4, {6, 5}, 3, 0.7, 1e-6);
  std::mt19937_64 rng(12);
  policy.network().initialize(rng, 0.333, 0.5);
  policy.setMirror(MpoMirror{randomInvolution(4, 13), randomInvolution(3, 14)});
  const Md x = randomMatrix(4, 5, 15), rm = randomMatrix(3, 5, 16), rs = randomMatrix(3, 5, 17);
  GaussianPolicy<double>::Workspace ws;
  EXPECT_LT(policyGradientError(policy, ws, x, rm, rs), kTolerance);
  ASSERT_EQ(ws.mean.cols(), 5);
}

TEST(EquivariantNetworks, CriticGradientsMatchFiniteDifferencesAndSampledEqualsForward) {
  Critic<double> critic(4, 3, {6, 5});
  std::mt19937_64 rng(18);
  critic.network().initialize(rng, 0.333, 0.5);
  critic.setMirror(MpoMirror{randomInvolution(4, 19), randomInvolution(3, 20)});
  const Md s = randomMatrix(4, 5, 21), a = randomMatrix(3, 5, 22, -0.9, 0.9), r = randomMatrix(1, 5, 23);
  Critic<double>::Workspace ws;
  EXPECT_LT(criticGradientError(critic, ws, s, a, r), kTolerance);
  // The per-state shortcut of the target evaluations gives the symmetrised Q too.
  const int samples = 3;
  const Md actions = randomMatrix(3, 5 * samples, 24, -1.5, 1.5);
  Md repeated(4, 5 * samples);
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < samples; ++i) repeated.col(j * samples + i) = s.col(j);
  }
  const Md direct = critic.forward(ws, repeated, actions);
  const Md sampled = critic.forwardSampled(ws, s, actions, samples);
  ASSERT_EQ(sampled.cols(), 5 * samples);
  EXPECT_LT((direct - sampled).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(EquivariantNetworks, PolicyCommutesWithTheMirrorToFloatRounding) {
  const MpoMirror mirror = quadrupedSizedMirror();
  GaussianPolicy<float> policy(78, {64, 64}, 12, 0.7f, 1e-6f);
  std::mt19937_64 rng(25);
  // Output weights of full scale: the plain network is far from symmetric.
  policy.network().initialize(rng, 0.333f, 1.0f);
  const Eigen::MatrixXf states = randomMatrix(78, 64, 26, -2.0, 2.0).cast<float>();
  const auto [plain_mean, plain_stddev] = mirrorErrors(policy, mirror, states);
  policy.setMirror(mirror);
  const auto [mean_error, stddev_error] = mirrorErrors(policy, mirror, states);
  EXPECT_GT(plain_mean, 0.1) << "the plain network is not a test of anything";
  EXPECT_GT(plain_stddev, 0.01);
  // Exact in real numbers; in float the two passes of a state may round differently.
  EXPECT_LT(mean_error, 1e-6 * plain_mean) << mean_error;
  EXPECT_LT(stddev_error, 1e-6 * plain_stddev) << stddev_error;
  // The learner's statistic agrees.
  GaussianPolicy<float>::Workspace ws;
  EXPECT_LT(policyMirrorError(policy, ws, mirror, states), 1e-6 * plain_mean);
}

TEST(EquivariantNetworks, CriticIsInvariantUnderTheMirror) {
  const MpoMirror mirror = quadrupedSizedMirror();
  Critic<float> critic(78, 12, {128, 128});
  std::mt19937_64 rng(27);
  critic.network().initialize(rng, 0.333f, 1.0f);
  const Eigen::MatrixXf s = randomMatrix(78, 64, 28, -2.0, 2.0).cast<float>();
  const Eigen::MatrixXf a = randomMatrix(12, 64, 29, -1.0, 1.0).cast<float>();
  Eigen::MatrixXf ms, ma;
  mirror.observation.applyToColumns(ms, s);
  mirror.action.applyToColumns(ma, a);
  Critic<float>::Workspace ws;
  const auto gap = [&]() {
    const Eigen::MatrixXf q = critic.forward(ws, s, a);
    const Eigen::MatrixXf q_mirrored = critic.forward(ws, ms, ma);
    return std::make_pair((q - q_mirrored).cwiseAbs().maxCoeff(), q.cwiseAbs().maxCoeff());
  };
  const auto [plain_gap, plain_scale] = gap();
  critic.setMirror(mirror);
  const auto [gap_value, scale] = gap();
  EXPECT_GT(plain_gap, 0.01f * plain_scale) << "the plain critic is not a test of anything";
  EXPECT_LE(gap_value, 1e-6f * scale) << gap_value;
}

TEST(EquivariantNetworks, NeedsAMirrorOfTheLearnersSizes) {
  GaussianPolicy<float> policy(3, {8}, 3, 0.7f, 1e-6f);
  Critic<float> critic(3, 3, {8});
  EXPECT_THROW(makeEquivariant(true, std::nullopt, policy, critic), std::invalid_argument);
  EXPECT_THROW(makeEquivariant(true, MpoMirror{randomInvolution(4, 1), randomInvolution(3, 2)}, policy, critic),
               std::invalid_argument);
  makeEquivariant(false, std::nullopt, policy, critic);
  EXPECT_FALSE(policy.mirror() || critic.mirror());
  makeEquivariant(true, testing::swapMirror(), policy, critic);
  EXPECT_TRUE(policy.mirror() && critic.mirror());
}

// On the exactly symmetric bandit whose data shows one half of the states only (as the augmented
// condition's test): the equivariant learner is symmetric everywhere by construction (its targets
// and its acting too), and the mirror loss makes the learner more symmetric than the normal one.
TEST(SymmetryConditions, EquivariantAndMirrorLossLearnersAreSymmetric) {
  testing::singleThread();
  const testing::Bandit task = testing::symmetricBandit();
  const MpoMirror mirror = testing::swapMirror();
  MpoConfig config = testing::smallConfig(task);
  MpoLearner normal(config, mirror);
  config.condition = Condition::kMirrorLoss;
  // At the default weight (1).
  MpoLearner penalised(config, mirror);
  config.condition = Condition::kEquivariant;
  MpoLearner equivariant(config, mirror);
  EXPECT_THROW({ MpoLearner no_mirror(config); }, std::invalid_argument);
  std::mt19937_64 data(21);
  MpoStatistics normal_stats, penalised_stats, equivariant_stats;
  for (int step = 0; step < 1000; ++step) {
    const TransitionBatch batch = testing::banditBatch(task, 64, data);
    normal_stats = normal.update(batch);
    penalised_stats = penalised.update(batch);
    equivariant_stats = equivariant.update(batch);
  }
  EXPECT_EQ(normal_stats.skipped_updates + penalised_stats.skipped_updates + equivariant_stats.skipped_updates, 0);
  EXPECT_EQ(normal_stats.mirror_loss, 0.0f);
  EXPECT_GT(penalised_stats.mirror_loss, 0.0f);
  std::mt19937_64 eval(22);
  Eigen::MatrixXf states(3, 256);
  for (int j = 0; j < 256; ++j) states.col(j) = task.state(eval);
  const float normal_error = normal.mirrorError(states, mirror);
  const float penalised_error = penalised.mirrorError(states, mirror);
  const float equivariant_error = equivariant.mirrorError(states, mirror);
  EXPECT_LT(penalised_error, 0.5f * normal_error) << "normal " << normal_error << " mirror_loss " << penalised_error;
  EXPECT_LT(equivariant_error, 1e-5f * normal_error) << equivariant_error;
  EXPECT_LT(equivariant_stats.policy_mirror_error, 1e-5f * normal_stats.policy_mirror_error);
  for (int j = 0; j < 8; ++j) {
    const Eigen::VectorXf s = states.col(j);
    EXPECT_LT((equivariant.act(mirror.observation.apply(s), false) - mirror.action.apply(equivariant.act(s, false)))
                  .norm(),
              1e-5f);
  }
  // The targets are symmetrised alike.
  GaussianPolicy<float>::Workspace ws;
  EXPECT_LT(policyMirrorError(equivariant.targetPolicy(), ws, mirror, states), 1e-5f * normal_error);
  EXPECT_TRUE(equivariant.targetCritic().mirror().has_value());
  // Both still learn the task where the data is.
  EXPECT_LT(testing::optimumError(penalised, task, 200, 5), 0.15f);
  EXPECT_LT(testing::optimumError(equivariant, task, 200, 5), 0.15f);

}

}  // namespace
}  // namespace quadruped_mpo
