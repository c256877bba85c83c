// The paper's augmentation: the extension builds exactly the mirrored batches, is the identity
// when off, and on an exactly symmetric task makes the learnt policy more symmetric.
#include <gtest/gtest.h>

#include <cmath>

#include "quadruped_mpo/core/mirror_augmentation.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "toy_tasks.h"

namespace quadruped_mpo {
namespace {

using quadruped_symmetry::SignedPermutation;
using testing::Bandit;
using testing::swapMirror;
using testing::symmetricBandit;

Eigen::MatrixXf counting(int rows, int cols, float start) {
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = start + static_cast<float>(i);
  return m;
}

TEST(MirrorAugmentation, CriticBatchIsOriginalThenMirroredWithTheSameTargets) {
  const MirrorAugmentation aug(true, swapMirror(), 3, 3);
  ASSERT_EQ(aug.copies(), 2);
  const Eigen::MatrixXf s = counting(3, 4, 1), a = counting(3, 4, 100);
  const Eigen::VectorXf y = counting(4, 1, -5);
  Eigen::MatrixXf s2, a2;
  Eigen::VectorXf y2;
  aug.criticBatch(s2, a2, y2, s, a, y);
  ASSERT_EQ(s2.cols(), 8);
  ASSERT_EQ(a2.cols(), 8);
  ASSERT_EQ(y2.size(), 8);
  for (int j = 0; j < 4; ++j) {
    EXPECT_TRUE(s2.col(j) == s.col(j));
    EXPECT_TRUE(a2.col(j) == a.col(j));
    EXPECT_EQ(y2(j), y(j));
    EXPECT_EQ(y2(4 + j), y(j));
    // Mirrored entries written out by hand.
    EXPECT_EQ(s2(0, 4 + j), s(1, j));
    EXPECT_EQ(s2(1, 4 + j), s(0, j));
    EXPECT_EQ(s2(2, 4 + j), -s(2, j));
    EXPECT_EQ(a2(0, 4 + j), a(1, j));
    EXPECT_EQ(a2(1, 4 + j), a(0, j));
    EXPECT_EQ(a2(2, 4 + j), -a(2, j));
  }
}

TEST(MirrorAugmentation, PolicyBatchMirrorsStatesAndSamplesAndReusesWeights) {
  const MirrorAugmentation aug(true, swapMirror(), 3, 3);
  const int b = 2, n = 3;
  const Eigen::MatrixXf states = counting(3, b, 1), samples = counting(3, b * n, 50), weights = counting(n, b, 0.5f);
  Eigen::MatrixXf states2, samples2, weights2;
  aug.policyStates(states2, states);
  aug.policySamples(samples2, weights2, samples, weights);
  ASSERT_EQ(states2.cols(), 2 * b);
  ASSERT_EQ(samples2.cols(), 2 * b * n);
  ASSERT_EQ(weights2.cols(), 2 * b);
  for (int j = 0; j < b; ++j) {
    EXPECT_TRUE(states2.col(b + j) == swapMirror().observation.apply(Eigen::VectorXf(states.col(j))));
    for (int i = 0; i < n; ++i) {
      // Sample i of mirrored state b + j is the mirror of sample i of state j, with its weight.
      EXPECT_TRUE(samples2.col((b + j) * n + i) == swapMirror().action.apply(Eigen::VectorXf(samples.col(j * n + i))));
      EXPECT_TRUE(samples2.col(j * n + i) == samples.col(j * n + i));
      EXPECT_EQ(weights2(i, b + j), weights(i, j));
      EXPECT_EQ(weights2(i, j), weights(i, j));
    }
  }
}

TEST(MirrorAugmentation, DisabledIsTheIdentityAndEnabledNeedsAMirror) {
  const MirrorAugmentation off(false, swapMirror(), 3, 3);
  EXPECT_EQ(off.copies(), 1);
  const Eigen::MatrixXf s = counting(3, 4, 1), a = counting(3, 4, 7);
  const Eigen::VectorXf y = counting(4, 1, 2);
  Eigen::MatrixXf s2, a2;
  Eigen::VectorXf y2;
  off.criticBatch(s2, a2, y2, s, a, y);
  EXPECT_TRUE(s2 == s);
  EXPECT_TRUE(a2 == a);
  EXPECT_TRUE(y2 == y);
  off.policyStates(s2, s);
  EXPECT_TRUE(s2 == s);
  EXPECT_THROW(MirrorAugmentation(true, std::nullopt, 3, 3), std::invalid_argument);
  EXPECT_THROW(MirrorAugmentation(true, swapMirror(), 4, 3), std::invalid_argument);
}

TEST(MirrorAugmentation, MirrorErrorMatchesItsDefinition) {
  GaussianPolicy<float> policy(3, {16, 16}, 3, 0.7f, 1e-6f);
  std::mt19937_64 rng(3);
  policy.network().initialize(rng, 0.333f, 1.0f);
  const MpoMirror mirror = swapMirror();
  const Eigen::MatrixXf s = Eigen::MatrixXf::Random(3, 10);
  GaussianPolicy<float>::Workspace ws;
  const float error = policyMirrorError(policy, ws, mirror, s);
  double direct = 0;
  for (int j = 0; j < 10; ++j) {
    GaussianPolicy<float>::Workspace w1, w2;
    policy.forward(w1, Eigen::MatrixXf(mirror.observation.apply(Eigen::VectorXf(s.col(j)))));
    policy.forward(w2, s.col(j));
    direct += (Eigen::VectorXf(w1.mean.col(0)) - mirror.action.apply(Eigen::VectorXf(w2.mean.col(0)))).norm();
  }
  EXPECT_NEAR(error, direct / 10, 1e-5);
  EXPECT_GT(error, 0.0f);
  // Under the identity mirror every policy is symmetric.
  const MpoMirror identity{SignedPermutation::identity(3), SignedPermutation::identity(3)};
  EXPECT_EQ(policyMirrorError(policy, ws, identity, s), 0.0f);
}

TEST(MirrorAugmentation, AugmentedLearnerBecomesMoreSymmetric) {
  testing::singleThread();
  const Bandit task = symmetricBandit();
  const MpoMirror mirror = swapMirror();
  // The optimum is equivariant: the task is exactly symmetric.
  std::mt19937_64 check(1);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXf s = task.state(check);
    EXPECT_LT((task.optimum(mirror.observation.apply(s)) - mirror.action.apply(task.optimum(s))).norm(), 1e-6f);
  }
  MpoConfig config = testing::smallConfig(task);
  MpoLearner normal(config, mirror);
  config.condition = Condition::kAugmented;
  MpoLearner augmented(config, mirror);
  std::mt19937_64 data(21);
  MpoStatistics normal_stats, augmented_stats;
  for (int step = 0; step < 1000; ++step) {
    const TransitionBatch batch = testing::banditBatch(task, 64, data);
    normal_stats = normal.update(batch);
    augmented_stats = augmented.update(batch);
  }
  std::mt19937_64 eval(22);
  Eigen::MatrixXf states(3, 256);
  for (int j = 0; j < 256; ++j) states.col(j) = task.state(eval);
  const float normal_error = normal.mirrorError(states, mirror);
  const float augmented_error = augmented.mirrorError(states, mirror);
  EXPECT_LT(augmented_error, 0.5f * normal_error) << "normal " << normal_error << " augmented " << augmented_error;
  // The statistics carry the same metric (on the batch's next states, before the step).
  EXPECT_TRUE(std::isfinite(normal_stats.policy_mirror_error));
  EXPECT_LT(augmented_stats.policy_mirror_error, normal_stats.policy_mirror_error);
  // Both still learn the task where the data is.
  EXPECT_LT(testing::optimumError(augmented, task, 200, 5), 0.15f);
}

}  // namespace
}  // namespace quadruped_mpo
