// The learner as a whole: it learns a contextual bandit's optimum, is deterministic per seed,
// refuses bad input without changing, skips non-finite steps, refreshes its targets on schedule.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "quadruped_mpo/core/adam.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_mpo/core/random_normal.h"
#include "toy_tasks.h"

namespace quadruped_mpo {
namespace {

using testing::Bandit;
using testing::banditBatch;
using testing::linearBandit;
using testing::optimumError;
using testing::smallConfig;

TEST(Adam, TwoStepsFollowTheBiasCorrectedFormula) {
  Eigen::VectorXf p(2), g(2);
  p << 1.0f, -2.0f;
  g << 0.5f, -4.0f;
  AdamState state(2);
  const AdamSettings s{0.1f, 0.9f, 0.999f, 1e-8f};
  adamStep(p, state, g, s);
  // Step 1: m_hat = g, v_hat = g^2, so each parameter moves by lr * sign(g).
  EXPECT_NEAR(p(0), 0.9f, 1e-6f);
  EXPECT_NEAR(p(1), -1.9f, 1e-6f);
  const Eigen::VectorXf g2 = Eigen::VectorXf::Constant(2, 1.0f);
  adamStep(p, state, g2, s);
  for (int i = 0; i < 2; ++i) {
    const double m = (0.9 * 0.1 * g(i) + 0.1 * g2(i)) / (1 - 0.81);
    const double v = (0.999 * 0.001 * g(i) * g(i) + 0.001 * g2(i) * g2(i)) / (1 - 0.999 * 0.999);
    const double first = i == 0 ? 0.9 : -1.9;
    EXPECT_NEAR(p(i), first - 0.1 * m / (std::sqrt(v) + 1e-8), 1e-6) << i;
  }
  EXPECT_EQ(state.steps, 2);
  Eigen::VectorXf wrong(3);
  EXPECT_THROW(adamStep(p, state, wrong, s), std::invalid_argument);
}

TEST(Adam, GlobalNormClippingScalesOnlyAboveTheLimit) {
  Eigen::VectorXf g(2);
  g << 30.0f, 40.0f;
  EXPECT_FLOAT_EQ(clipByGlobalNorm(g, 10.0f), 50.0f);
  EXPECT_NEAR(g.norm(), 10.0f, 1e-5f);
  EXPECT_NEAR(g(0) / g(1), 0.75f, 1e-6f);
  g << 3.0f, 4.0f;
  EXPECT_FLOAT_EQ(clipByGlobalNorm(g, 10.0f), 5.0f);
  EXPECT_EQ(g(0), 3.0f);
}

TEST(RandomNormal, MomentsAndDeterminism) {
  std::mt19937_64 a(1), b(1);
  Eigen::MatrixXf x(7, 3001), y(7, 3001);
  fillStandardNormal(x, a);
  fillStandardNormal(y, b);
  EXPECT_TRUE(x == y);
  const Eigen::ArrayXd v = Eigen::Map<Eigen::VectorXf>(x.data(), x.size()).cast<double>().array();
  EXPECT_NEAR(v.mean(), 0.0, 0.02);
  EXPECT_NEAR((v - v.mean()).square().mean(), 1.0, 0.03);
  EXPECT_NEAR((v.abs() < 1.0).cast<double>().mean(), 0.6827, 0.01);
  EXPECT_LE(v.abs().maxCoeff(), 5.8);
}

TEST(MpoLearner, LearnsTheOptimumOfAContextualBandit) {
  testing::singleThread();
  const Bandit task = linearBandit();
  MpoLearner learner(smallConfig(task));
  std::mt19937_64 data(11);
  const float before = optimumError(learner, task, 200, 5);
  MpoStatistics stats;
  for (int step = 0; step < 2500; ++step) stats = learner.update(banditBatch(task, 64, data));
  const float after = optimumError(learner, task, 200, 5);
  EXPECT_GT(before, 0.3f);
  EXPECT_LT(after, 0.1f) << "before " << before;
  EXPECT_EQ(stats.steps, 2500);
  EXPECT_EQ(stats.skipped_updates, 0);
  // The critic fits the bandit's rewards and the policy narrows.
  EXPECT_LT(stats.critic_loss, 0.01f);
  EXPECT_LT(stats.mean_policy_stddev, 0.5f);
  EXPECT_TRUE(std::isnan(stats.policy_mirror_error));  // no mirror given
}

TEST(MpoLearner, StatisticsReportTheConstraints) {
  testing::singleThread();
  const Bandit task = linearBandit();
  MpoConfig config = smallConfig(task);
  MpoLearner learner(config);
  std::mt19937_64 data(12);
  MpoStatistics first = learner.update(banditBatch(task, 64, data)), stats;
  // Initial duals: softplus of the raw values.
  EXPECT_NEAR(first.temperature, std::log1p(std::exp(config.init_log_temperature)), 1e-5f);
  EXPECT_NEAR(first.alpha_mean, std::log1p(std::exp(config.init_log_alpha_mean)), 1e-5f);
  EXPECT_NEAR(first.alpha_stddev, std::log1p(std::exp(config.init_log_alpha_stddev)), 1e-4f);
  EXPECT_NEAR(first.mean_policy_stddev, 0.7f, 0.01f);
  for (int step = 0; step < 1500; ++step) stats = learner.update(banditBatch(task, 64, data));
  // The temperature dual holds the E-step KL near epsilon, the M-step stays near its bounds.
  EXPECT_NEAR(stats.kl_e_step, config.epsilon, 0.05f);
  EXPECT_LT(stats.kl_mean, 10 * config.epsilonMeanPerDimension());
  EXPECT_LT(stats.temperature, first.temperature);
  for (int i = 0; i < learner.rawDuals().size(); ++i) EXPECT_GE(learner.rawDuals()(i), config.dual_floor);
}

TEST(MpoLearner, SameSeedSameNumbersOtherSeedOthers) {
  const Bandit task = linearBandit();
  MpoConfig config = smallConfig(task);
  MpoLearner a(config), b(config);
  config.seed = 8;
  MpoLearner c(config);
  std::mt19937_64 data(13);
  for (int step = 0; step < 30; ++step) {
    const TransitionBatch batch = banditBatch(task, 32, data);
    a.update(batch);
    b.update(batch);
    c.update(batch);
  }
  EXPECT_TRUE(a.policyParameters() == b.policyParameters());
  EXPECT_TRUE(a.critic().network().parameters() == b.critic().network().parameters());
  EXPECT_FALSE(a.policyParameters() == c.policyParameters());
  const Eigen::VectorXf s = Eigen::VectorXf::Constant(3, 0.2f);
  EXPECT_TRUE(a.act(s, true) == b.act(s, true));
}

TEST(MpoLearner, TheThreadCountDoesNotChangeTheNumbers) {
  // The learner splits its work itself (chunks of states, critic beside policy), each product on
  // one thread: one or two threads give the same bits. The categorical critic too (critic_atoms),
  // whose chunks also write the mixture distributions.
  const Bandit task = linearBandit();
  for (const int atoms : {0, 51}) {
    SCOPED_TRACE(atoms);
    MpoConfig config = smallConfig(task);
    config.condition = Condition::kAugmented;
    config.critic_atoms = atoms;
    config.critic_value_min = -10.0f;
    config.critic_value_max = 10.0f;
    const MpoMirror mirror{quadruped_symmetry::SignedPermutation({1, 0, 2}, {1, 1, -1}),
                           quadruped_symmetry::SignedPermutation({0, 1}, {1, -1})};
    Eigen::VectorXf parameters[2];
    for (int threads = 1; threads <= 2; ++threads) {
      Eigen::setNbThreads(threads);
      MpoLearner learner(config, mirror);
      std::mt19937_64 data(17);
      for (int step = 0; step < 5; ++step) learner.update(banditBatch(task, 96, data));
      parameters[threads - 1].resize(learner.policyParameters().size() + learner.critic().network().numParameters());
      parameters[threads - 1] << learner.policyParameters(), learner.critic().network().parameters();
    }
    testing::singleThread();
    EXPECT_TRUE(parameters[0] == parameters[1]);
  }
}

TEST(MpoLearner, ActGivesTheMeanOrASample) {
  const Bandit task = linearBandit();
  MpoLearner learner(smallConfig(task));
  const Eigen::VectorXf s = Eigen::VectorXf::Constant(3, -0.4f);
  const Eigen::VectorXf mean = learner.act(s, false);
  EXPECT_TRUE(mean == learner.act(s, false));
  // Samples scatter around the mean with the initial stddev 0.7.
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(2), sum_sq = Eigen::VectorXd::Zero(2);
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd d = (learner.act(s, true) - mean).cast<double>();
    sum += d;
    sum_sq += d.cwiseAbs2();
  }
  for (int d = 0; d < 2; ++d) {
    EXPECT_NEAR(sum(d) / n, 0.0, 0.05);
    EXPECT_NEAR(std::sqrt(sum_sq(d) / n), 0.7, 0.05);
  }
  EXPECT_THROW(learner.act(Eigen::VectorXf::Zero(4), true), std::invalid_argument);
  Eigen::VectorXf bad = s;
  bad(1) = std::numeric_limits<float>::infinity();
  try {
    learner.act(bad, false);
    FAIL() << "non-finite observation accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("observation(1, 0)"), std::string::npos) << e.what();
  }
}

TEST(MpoLearner, BadBatchesAreRefusedByNameAndChangeNothing) {
  const Bandit task = linearBandit();
  MpoLearner learner(smallConfig(task));
  std::mt19937_64 data(14);
  const Eigen::VectorXf before = learner.policyParameters();
  auto expectRefused = [&](TransitionBatch batch, const std::string& field) {
    try {
      learner.update(batch);
      FAIL() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  TransitionBatch b = banditBatch(task, 8, data);
  b.reward(3) = std::nanf("");
  expectRefused(b, "batch.reward(3, 0)");
  b = banditBatch(task, 8, data);
  b.next_observation(2, 5) = -std::numeric_limits<float>::infinity();
  expectRefused(b, "batch.next_observation(2, 5)");
  b = banditBatch(task, 8, data);
  b.action.conservativeResize(3, 8);
  expectRefused(b, "batch.action is 3x8");
  b = banditBatch(task, 8, data);
  b.discount(0) = 1.5f;
  expectRefused(b, "batch.discount(0)");
  expectRefused(TransitionBatch(), "empty");
  EXPECT_TRUE(learner.policyParameters() == before);
  EXPECT_EQ(learner.steps(), 0);
}

TEST(MpoLearner, NonFiniteLossSkipsTheStepAndCountsIt) {
  const Bandit task = linearBandit();
  MpoLearner learner(smallConfig(task));
  std::mt19937_64 data(15);
  learner.update(banditBatch(task, 16, data));
  const Eigen::VectorXf policy = learner.policyParameters();
  const Eigen::VectorXf critic = learner.critic().network().parameters();
  const Eigen::VectorXf duals = learner.rawDuals();
  // Finite inputs whose squared TD error overflows float.
  TransitionBatch b = banditBatch(task, 16, data);
  b.reward.setConstant(3e38f);
  const MpoStatistics stats = learner.update(b);
  EXPECT_TRUE(stats.skipped);
  EXPECT_EQ(stats.skipped_updates, 1);
  EXPECT_EQ(stats.steps, 1);
  EXPECT_TRUE(learner.policyParameters() == policy);
  EXPECT_TRUE(learner.critic().network().parameters() == critic);
  EXPECT_TRUE(learner.rawDuals() == duals);
  // And learning goes on afterwards.
  EXPECT_FALSE(learner.update(banditBatch(task, 16, data)).skipped);
  EXPECT_EQ(learner.steps(), 2);
}

TEST(MpoLearner, TargetsAreCopiedEveryPeriod) {
  const Bandit task = linearBandit();
  MpoConfig config = smallConfig(task);
  config.target_update_period = 5;
  MpoLearner learner(config);
  std::mt19937_64 data(16);
  for (int step = 1; step <= 12; ++step) {
    learner.update(banditBatch(task, 16, data));
    // Copies happen before steps 0, 5, 10: after step 6 the target is the online net of step 5.
    const bool same = learner.targetPolicy().network().parameters() == learner.policyParameters();
    EXPECT_FALSE(same) << "step " << step;
    if (step == 5 || step == 10) {
      const Eigen::VectorXf online = learner.policyParameters();
      const Eigen::VectorXf critic = learner.critic().network().parameters();
      learner.update(banditBatch(task, 16, data));
      ++step;
      EXPECT_FALSE(learner.targetPolicy().network().parameters() == learner.policyParameters());
      EXPECT_TRUE(learner.targetPolicy().network().parameters() == online);
      EXPECT_TRUE(learner.targetCritic().network().parameters() == critic);
    }
  }
}

TEST(MpoLearner, AugmentationNeedsAMirrorOfTheRightSize) {
  const Bandit task = linearBandit();
  MpoConfig config = smallConfig(task);
  config.condition = Condition::kAugmented;
  EXPECT_THROW(MpoLearner{config}, std::invalid_argument);
  MpoMirror wrong{quadruped_symmetry::SignedPermutation::identity(4), quadruped_symmetry::SignedPermutation::identity(2)};
  EXPECT_THROW(MpoLearner(config, wrong), std::invalid_argument);
  config.batch_size = 0;
  EXPECT_THROW(MpoLearner{config}, std::invalid_argument);
}

}  // namespace
}  // namespace quadruped_mpo
