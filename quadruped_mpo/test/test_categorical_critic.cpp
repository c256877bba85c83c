// The categorical (distributional) critic, critic_atoms >= 2: the C51 projection against a case
// worked by hand, the cross-entropy's gradient by finite differences, the E-step's sampled pass,
// a learner that finds a constant reward's value, refused settings (checkpoints: test_checkpoint).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "quadruped_mpo/core/categorical_critic.h"
#include "quadruped_mpo/core/critic.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "finite_difference.h"
#include "toy_tasks.h"

namespace quadruped_mpo {
namespace {

using Md = Eigen::MatrixXd;
using Vd = Eigen::VectorXd;
using testing::numericalGradient;
using testing::randomMatrix;
using testing::relativeError;

// Support 0, 1, 2, 3, 4 (5 atoms on [0, 4]).
const CategoricalSupport kFive{5, 0.0, 4.0};

// By hand: reward 0.5, discount 0.5 maps atoms 0..4 to 0.5, 1, 1.5, 2, 2.5: a mass on 0.5 splits
// half and half between atoms 0 and 1, the one on 1 stays whole.
TEST(CategoricalProjection, SplitsMassLinearlyBetweenNeighbours) {
  Md p(5, 1);
  p << 0.1, 0.2, 0.3, 0.25, 0.15;
  Md projected;
  categoricalProjection<double>(projected, p, Vd::Constant(1, 0.5), Vd::Constant(1, 0.5), kFive);
  Md expected(5, 1);
  expected << 0.5 * 0.1, 0.5 * 0.1 + 0.2 + 0.5 * 0.3, 0.5 * 0.3 + 0.25 + 0.5 * 0.15, 0.5 * 0.15, 0.0;
  EXPECT_LT((projected - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(projected.sum(), 1.0, 1e-15);
}

// Beyond the ends the mass goes to the end atoms: reward 3 and discount 1 move atoms 2..4 above 4;
// reward -10 moves all below 0. A quarter of the spacing splits 3 : 1.
TEST(CategoricalProjection, ClipsToTheEndsAndKeepsTheMass) {
  Md p = Md::Constant(5, 3, 0.2);
  p.col(2) << 0.4, 0.0, 0.0, 0.6, 0.0;
  Vd reward(3), discount(3);
  reward << 3.0, -10.0, 0.25;
  discount << 1.0, 1.0, 1.0;
  Md projected;
  categoricalProjection<double>(projected, p, reward, discount, kFive);
  Md expected(5, 3);
  expected.col(0) << 0.0, 0.0, 0.0, 0.2, 0.8;   // 3, 4, then 5, 6, 7 clipped to 4
  expected.col(1) << 1.0, 0.0, 0.0, 0.0, 0.0;   // all below 0
  expected.col(2) << 0.75 * 0.4, 0.25 * 0.4, 0.0, 0.75 * 0.6, 0.25 * 0.6;
  EXPECT_LT((projected - expected).cwiseAbs().maxCoeff(), 1e-15);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(projected.col(j).sum(), 1.0, 1e-15);
  // A terminal transition (discount 0) puts all mass at the reward.
  categoricalProjection<double>(projected, p.col(0), Vd::Constant(1, 2.0), Vd::Zero(1), kFive);
  EXPECT_NEAR(projected(2, 0), 1.0, 1e-15);
}

// The loss's gradient w.r.t. the critic's parameters (through backward) by central differences,
// plain and mirror-symmetrised (the mirror averages the logits).
TEST(CategoricalCritic, CrossEntropyGradientMatchesFiniteDifferences) {
  for (const bool mirrored : {false, true}) {
    const CategoricalSupport support{7, -1.0, 2.0};
    Critic<double> critic(3, 3, {6, 5}, false, support);
    std::mt19937_64 rng(5);
    critic.network().initialize(rng, 0.333, 0.5);
    if (mirrored) {
      const MpoMirror m = testing::swapMirror();
      critic.setMirror(m);
    }
    EXPECT_EQ(critic.outputs(), 7);
    const Md s = randomMatrix(3, 4, 51), a = randomMatrix(3, 4, 52, -0.9, 0.9);
    Md targets;
    softmaxColumns<double>(targets, randomMatrix(7, 4, 53, -2, 2));
    Critic<double>::Workspace ws;
    Md grad_logits;
    categoricalCrossEntropy<double>(grad_logits, critic.forward(ws, s, a), targets);
    Vd grad = Vd::Zero(critic.network().numParameters());
    critic.backward(grad, ws, grad_logits);
    Vd& p = critic.network().parameters();
    Md unused;
    auto loss = [&]() { return categoricalCrossEntropy<double>(unused, critic.forward(ws, s, a), targets); };
    const double worst = relativeError(grad, numericalGradient(loss, p.data(), p.size()));
    EXPECT_LT(worst, 1e-6) << "mirrored " << mirrored;
  }
}

// The loss is the cross-entropy, and its gradient w.r.t. the logits p - target over the batch.
TEST(CategoricalCritic, CrossEntropyIsWrittenOut) {
  const Md logits = randomMatrix(4, 3, 61, -3, 3);
  Md targets, p;
  softmaxColumns<double>(targets, randomMatrix(4, 3, 62));
  softmaxColumns<double>(p, logits);
  Md grad;
  const double loss = categoricalCrossEntropy<double>(grad, logits, targets);
  EXPECT_NEAR(loss, -(targets.array() * p.array().log()).sum() / 3, 1e-12);
  EXPECT_LT((grad - (p - targets) / 3).cwiseAbs().maxCoeff(), 1e-15);
}

// The E-step's sampled pass gives forward's logits, and values() their expectation.
TEST(CategoricalCritic, SampledForwardEqualsForwardAndValuesAreExpectations) {
  for (const bool mirrored : {false, true}) {
    Critic<float> critic(3, 3, {16, 8}, false, CategoricalSupport{11, 0.0, 10.0});
    std::mt19937_64 rng(8);
    critic.network().initialize(rng, 0.333f, 1.0f);
    if (mirrored) critic.setMirror(testing::swapMirror());
    const int states = 4, samples = 3;
    const Eigen::MatrixXf s = randomMatrix(3, states, 25).cast<float>();
    const Eigen::MatrixXf a = randomMatrix(3, states * samples, 26, -1.5, 1.5).cast<float>();
    const Eigen::MatrixXf repeated = testing::repeatColumns(s, samples);
    Critic<float>::Workspace ws;
    const Eigen::MatrixXf direct = critic.forward(ws, repeated, a);
    const Eigen::MatrixXf sampled = critic.forwardSampled(ws, s, a, samples);
    ASSERT_EQ(sampled.rows(), 11);
    ASSERT_EQ(sampled.cols(), states * samples);
    EXPECT_LT((direct - sampled).cwiseAbs().maxCoeff(), 1e-5f);
    const Eigen::MatrixXf q = critic.values(ws, repeated, a);
    Eigen::MatrixXf p;
    softmaxColumns<float>(p, direct);
    const Eigen::VectorXf z = Eigen::VectorXf::LinSpaced(11, 0.0f, 10.0f);
    for (int c = 0; c < q.cols(); ++c) EXPECT_NEAR(q(0, c), p.col(c).dot(z), 1e-5f);
  }
}

// A constant reward 1 every step with discount 0.9 (n-step 1): Q = 1 / (1 - 0.9) = 10 everywhere.
// The categorical learner (51 atoms on [0, 20]) gets there from its initial ~10 (the support's
// middle) moved away first by a target of 0: its expected Q rises back to 10.
MpoConfig constantRewardConfig() {
  MpoConfig c = testing::smallConfig(testing::linearBandit());
  c.critic_atoms = 51;
  c.critic_value_min = 0.0f;
  c.critic_value_max = 20.0f;
  c.critic_learning_rate = 3e-3f;
  c.target_update_period = 10;
  return c;
}

TransitionBatch constantRewardBatch(float reward, float discount, std::mt19937_64& rng) {
  TransitionBatch b = testing::banditBatch(testing::linearBandit(), 64, rng);
  b.reward.setConstant(reward);
  b.discount.setConstant(discount);
  return b;
}

TEST(CategoricalCritic, LearnerFindsAConstantRewardsValue) {
  testing::singleThread();
  MpoLearner learner(constantRewardConfig());
  std::mt19937_64 data(3);
  MpoStatistics stats;
  // First a terminal reward 2: Q = 2.
  for (int step = 0; step < 300; ++step) stats = learner.update(constantRewardBatch(2.0f, 0.0f, data));
  EXPECT_NEAR(stats.q_mean, 2.0f, 0.3f);
  for (int step = 0; step < 3000; ++step) {
    stats = learner.update(constantRewardBatch(1.0f, 0.9f, data));
    ASSERT_TRUE(std::isfinite(stats.critic_loss)) << step;
    ASSERT_TRUE(std::isfinite(stats.policy_loss)) << step;
  }
  EXPECT_EQ(stats.skipped_updates, 0);
  EXPECT_NEAR(stats.q_mean, 10.0f, 0.5f);
  EXPECT_NEAR(stats.mean_target, 10.0f, 0.5f);
  EXPECT_EQ(learner.critic().network().outputSize(), 51);
}

// The augmented condition trains on the mirrored batch with the same target distributions.
TEST(CategoricalCritic, AugmentedLearnerTrains) {
  testing::singleThread();
  MpoConfig config = constantRewardConfig();
  config.condition = Condition::kAugmented;
  using quadruped_symmetry::SignedPermutation;
  const MpoMirror mirror{SignedPermutation({1, 0, 2}, {1, 1, -1}), SignedPermutation({1, 0}, {1, 1})};
  MpoLearner learner(config, mirror);
  std::mt19937_64 data(4);
  MpoStatistics stats;
  for (int step = 0; step < 300; ++step) stats = learner.update(constantRewardBatch(2.0f, 0.0f, data));
  EXPECT_NEAR(stats.q_mean, 2.0f, 0.3f);
  EXPECT_EQ(stats.skipped_updates, 0);
}

// Bad settings are refused naming the field.
TEST(CategoricalCritic, BadSettingsAreRefusedByName) {
  auto refusal = [](void (*change)(MpoConfig&)) {
    MpoConfig c;
    change(c);
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal([](MpoConfig& c) { c.critic_atoms = -1; }).find("critic_atoms"), std::string::npos);
  EXPECT_NE(refusal([](MpoConfig& c) { c.critic_value_max = -5.0f; }).find("critic_value_max"), std::string::npos);
  EXPECT_NE(refusal([](MpoConfig& c) { c.critic_value_max = 0.0f; }).find("critic_value_max"), std::string::npos);
  EXPECT_NE(refusal([](MpoConfig& c) { c.critic_value_min = NAN; }).find("critic_value_min"), std::string::npos);
  EXPECT_NE(refusal([](MpoConfig& c) { c.critic_value_max = INFINITY; }).find("critic_value_max"), std::string::npos);
  EXPECT_EQ(refusal([](MpoConfig& c) { c.critic_atoms = 51; }), "accepted");
  EXPECT_EQ(refusal([](MpoConfig& c) { c.critic_atoms = 1; }), "accepted");
}

}  // namespace
}  // namespace quadruped_mpo
