// The observation normaliser (observation_normalization): its running moments against direct
// statistics, the replay's moments through eviction and checkpoints, the networks with a
// normaliser against the plain network at the normalised input, and the mirror.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "finite_difference.h"
#include "network_gradient_checks.h"
#include "quadruped_mpo/core/critic.h"
#include "quadruped_mpo/core/gaussian_policy.h"
#include "quadruped_mpo/core/observation_normalizer.h"
#include "quadruped_mpo/core/replay_buffer.h"

namespace quadruped_mpo {
namespace {

using quadruped_symmetry::SignedPermutation;
using testing::criticGradientError;
using testing::policyGradientError;
using testing::randomMatrix;
using Md = Eigen::MatrixXd;
using Vd = Eigen::VectorXd;

constexpr double kTolerance = 1e-6;

// Observation i of a set: offsets and spreads that differ per entry.
Eigen::VectorXf observationOf(int i) {
  return Eigen::Vector3f(std::sin(0.7f * i) + 3.0f, 0.01f * i, -2.0f * std::cos(1.3f * i));
}

// Mean and population variance of the columns of xs, directly.
void directStats(const std::vector<Eigen::VectorXf>& xs, Vd* mean, Vd* var) {
  *mean = Vd::Zero(xs.front().size());
  for (const auto& x : xs) *mean += x.cast<double>();
  *mean /= static_cast<double>(xs.size());
  *var = Vd::Zero(mean->size());
  for (const auto& x : xs) *var += (x.cast<double>() - *mean).cwiseAbs2();
  *var /= static_cast<double>(xs.size());
}

void expectMomentsOf(const ObservationMoments& m, const std::vector<Eigen::VectorXf>& xs) {
  Vd mean, var;
  directStats(xs, &mean, &var);
  EXPECT_EQ(m.count, static_cast<std::int64_t>(xs.size()));
  EXPECT_LT((m.mean() - mean).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((m.variance() - var).cwiseAbs().maxCoeff(), 1e-9);
}

// The normaliser written out: clip((s - mean) / sqrt(var + 1e-4), -10, 10).
Md normalisedByHand(const Md& s, const ObservationNormalizer& n) {
  Md out(s.rows(), s.cols());
  for (Eigen::Index c = 0; c < s.cols(); ++c) {
    for (Eigen::Index r = 0; r < s.rows(); ++r) {
      out(r, c) = std::min(10.0, std::max(-10.0, (s(r, c) - n.shift()[r]) * n.scale()[r]));
    }
  }
  return out;
}

// A normaliser of 4 entries with a far offset and small spreads, so that inputs are moved.
ObservationNormalizer someNormalizer() {
  ObservationMoments m(4);
  std::mt19937_64 rng(5);
  std::normal_distribution<float> normal;
  for (int i = 0; i < 50; ++i) m.add(Eigen::Vector4f(2 + 0.5f * normal(rng), -1 + 0.1f * normal(rng), normal(rng), 3 * normal(rng)));
  return ObservationNormalizer::fromMoments(m);
}

TEST(ObservationMoments, EqualDirectStatisticsAlsoAfterRemovals) {
  ObservationMoments m(3);
  std::vector<Eigen::VectorXf> held;
  for (int i = 0; i < 40; ++i) {
    m.add(observationOf(i));
    held.push_back(observationOf(i));
  }
  expectMomentsOf(m, held);
  // The first 25 leave, as a replay evicts.
  for (int i = 0; i < 25; ++i) m.remove(observationOf(i));
  held.erase(held.begin(), held.begin() + 25);
  expectMomentsOf(m, held);
  m.clear();
  EXPECT_EQ(m.count, 0);
  EXPECT_TRUE(m.mean().isZero());
  EXPECT_TRUE(ObservationNormalizer::fromMoments(m).isIdentity());
}

TEST(ObservationNormalizer, IsTheDefinitionAndClips) {
  ObservationMoments m(3);
  for (int i = 0; i < 30; ++i) m.add(observationOf(i));
  const ObservationNormalizer n = ObservationNormalizer::fromMoments(m);
  EXPECT_LT((n.shift().cast<double>() - m.mean()).cwiseAbs().maxCoeff(), 1e-6);
  const Vd expected_scale = (m.variance().array() + 1e-4).rsqrt();
  EXPECT_LT(((n.scale().cast<double>() - expected_scale).array() / expected_scale.array()).abs().maxCoeff(), 1e-6);
  Md s = randomMatrix(3, 6, 3, -3.0, 3.0);
  s(1, 2) = 1e3;  // far outside: clipped to 10
  Md out;
  n.apply<double>(s, out);
  EXPECT_LT((out - normalisedByHand(s, n)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(out(1, 2), 10.0);
  EXPECT_THROW(ObservationNormalizer(Eigen::Vector2f(0, 0), Eigen::Vector2f(1, 0)), std::invalid_argument);
}

TEST(ObservationNormalizer, ReplayEvictionKeepsTheMomentsOfWhatItHolds) {
  ReplayBufferConfig config;
  config.capacity = 7;
  config.chunk_size = 3;
  config.track_observation_moments = true;
  ReplayBuffer replay(3, 1, config);
  const Eigen::VectorXf a = Eigen::VectorXf::Zero(1);
  for (int i = 0; i < 20; ++i) {
    replay.add(observationOf(i), a, 0.0f, 1.0f, observationOf(i + 1));
    std::vector<Eigen::VectorXf> held;
    for (int64_t k = 0; k < replay.size(); ++k) held.push_back(replay.at(k).observation);
    expectMomentsOf(replay.observationMoments(), held);
  }
  // A checkpoint's copy has the running sums to the bit.
  ReplayBuffer copy(3, 1, config);
  copy.deserialize(replay.serialize());
  EXPECT_EQ(copy.observationMoments().count, replay.observationMoments().count);
  EXPECT_TRUE(copy.observationMoments().sum == replay.observationMoments().sum);
  EXPECT_TRUE(copy.observationMoments().sum_squares == replay.observationMoments().sum_squares);
  // Off: nothing kept, and the blob is the plain one.
  ReplayBufferConfig plain = config;
  plain.track_observation_moments = false;
  ReplayBuffer untracked(3, 1, plain);
  untracked.add(observationOf(0), a, 0.0f, 1.0f, observationOf(1));
  EXPECT_EQ(untracked.observationMoments().count, 0);
  EXPECT_EQ(untracked.observationMoments().size(), 0);
  replay.clear();
  EXPECT_EQ(replay.observationMoments().count, 0);
}

TEST(ObservationNormalizer, PolicyIsTheNetworkAtTheNormalisedInput) {
  GaussianPolicy<double> policy(4, {6, 5}, 2, 0.5, 1e-3);
  std::mt19937_64 rng(21);
  policy.network().initialize(rng, 0.333, 0.5);
  GaussianPolicy<double> plain = policy;
  policy.setObservationNormalizer(someNormalizer());
  const Md s = randomMatrix(4, 5, 22, -3.0, 3.0);
  GaussianPolicy<double>::Workspace ws, plain_ws;
  policy.forward(ws, s);
  plain.forward(plain_ws, normalisedByHand(s, policy.observationNormalizer()));
  EXPECT_LT((ws.mean - plain_ws.mean).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((ws.stddev - plain_ws.stddev).cwiseAbs().maxCoeff(), 1e-12);
  // Backward uses the same normalised input: finite differences of the parameters.
  const Md rm = randomMatrix(2, 5, 23), rs = randomMatrix(2, 5, 24);
  EXPECT_LT(policyGradientError(policy, ws, s, rm, rs), kTolerance);
  // Symmetrised too.
  const MpoMirror mirror{SignedPermutation({1, 0, 2, 3}, {1, 1, -1, 1}), SignedPermutation({1, 0}, {1, 1})};
  policy.setMirror(mirror);
  EXPECT_LT(policyGradientError(policy, ws, s, rm, rs), kTolerance);
}

TEST(ObservationNormalizer, CriticNormalisesTheObservationOnly) {
  Critic<double> critic(4, 2, {6, 5});
  std::mt19937_64 rng(31);
  critic.network().initialize(rng, 0.333, 0.5);
  Critic<double> plain = critic;
  critic.setObservationNormalizer(someNormalizer());
  const Md s = randomMatrix(4, 5, 32, -3.0, 3.0), a = randomMatrix(2, 5, 33, -0.9, 0.9);
  Critic<double>::Workspace ws, plain_ws;
  const Md q = critic.forward(ws, s, a);
  const Md normalised = normalisedByHand(s, critic.observationNormalizer());
  EXPECT_LT((q - plain.forward(plain_ws, normalised, a)).cwiseAbs().maxCoeff(), 1e-12);
  // The E-step's sampled pass: the same as the direct one over repeated states.
  Md repeated(4, 10), actions = randomMatrix(2, 10, 34, -0.9, 0.9);
  for (int j = 0; j < 5; ++j) repeated.col(2 * j) = repeated.col(2 * j + 1) = s.col(j);
  const Md direct = critic.forward(ws, repeated, actions);
  EXPECT_LT((critic.forwardSampled(ws, s, actions, 2) - direct).cwiseAbs().maxCoeff(), 1e-12);
  Md repeated_normalised(4, 10);
  for (int j = 0; j < 5; ++j) repeated_normalised.col(2 * j) = repeated_normalised.col(2 * j + 1) = normalised.col(j);
  EXPECT_LT((direct - plain.forward(plain_ws, repeated_normalised, actions)).cwiseAbs().maxCoeff(), 1e-12);
  // Parameter gradients against finite differences.
  EXPECT_LT(criticGradientError(critic, ws, s, a, randomMatrix(1, 5, 35)), kTolerance);
}

// The symmetrised moments: those of the data with its mirror image, and a normaliser from them
// commutes with the mirror (M normalise(s) == normalise(M s)).
TEST(ObservationNormalizer, SymmetrisedCommutesWithTheMirror) {
  const SignedPermutation mirror({1, 0, 2}, {1, 1, -1});
  ObservationMoments m(3), both(3);
  std::vector<Eigen::VectorXf> union_set;
  for (int i = 0; i < 30; ++i) {
    m.add(observationOf(i));
    union_set.push_back(observationOf(i));
    union_set.push_back(mirror.apply(Eigen::VectorXf(observationOf(i))));
  }
  const ObservationMoments sym = m.symmetrised(mirror);
  expectMomentsOf(sym, union_set);
  // The formula of the header: mean (m + M m) / 2, var (v + P v) / 2 + ((m - M m) / 2)^2.
  const Vd mean = m.mean(), var = m.variance(), mirrored_mean = mirror.apply(mean);
  Vd permuted_var(3);
  for (int i = 0; i < 3; ++i) permuted_var[i] = var[mirror.perm()[i]];
  EXPECT_LT((sym.mean() - 0.5 * (mean + mirrored_mean)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((sym.variance() - (0.5 * (var + permuted_var) + (0.5 * (mean - mirrored_mean)).cwiseAbs2())).cwiseAbs().maxCoeff(),
            1e-9);
  const ObservationNormalizer n = ObservationNormalizer::fromMoments(sym);
  Eigen::MatrixXf s = randomMatrix(3, 8, 41, -4.0, 4.0).cast<float>(), ms, ns, mns, nms;
  mirror.applyToColumns(ms, s);
  n.apply<float>(s, ns);
  mirror.applyToColumns(mns, ns);
  n.apply<float>(ms, nms);
  EXPECT_TRUE(mns == nms);
}

}  // namespace
}  // namespace quadruped_mpo
