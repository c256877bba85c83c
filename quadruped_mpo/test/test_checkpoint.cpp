// Learner checkpoints: a round trip continues bit-identically; damaged or foreign files are
// refused with a message naming the file and the problem, and the learner stays as it was.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/crc32.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "toy_tasks.h"

namespace quadruped_mpo {
namespace {

using testing::Bandit;
using testing::linearBandit;

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::singleThread();
    path_ = ::testing::TempDir() + "mpo_checkpoint_" + std::to_string(::getpid()) + ".bin";
    config_ = testing::smallConfig(linearBandit());
    config_.target_update_period = 7;  // a copy falls inside the continued run
  }
  void TearDown() override { std::remove(path_.c_str()); }

  // The learner's whole observable state, for exact comparisons.
  static Eigen::VectorXf fingerprint(const MpoLearner& l) {
    const Eigen::VectorXf& p = l.policyParameters();
    const Eigen::VectorXf& tp = l.targetPolicy().network().parameters();
    const Eigen::VectorXf& c = l.critic().network().parameters();
    const Eigen::VectorXf& tc = l.targetCritic().network().parameters();
    Eigen::VectorXf all(p.size() + tp.size() + c.size() + tc.size() + l.rawDuals().size() + 2);
    all << p, tp, c, tc, l.rawDuals(), static_cast<float>(l.steps()), static_cast<float>(l.skippedUpdates());
    return all;
  }

  // Expects load to throw std::runtime_error mentioning the path and what, with nothing changed.
  void expectRefused(MpoLearner& learner, const std::string& what) {
    const Eigen::VectorXf before = fingerprint(learner);
    try {
      learner.load(path_);
      FAIL() << "loaded a bad file (" << what << ")";
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path_), std::string::npos) << message;
      EXPECT_NE(message.find(what), std::string::npos) << message;
    }
    EXPECT_TRUE(fingerprint(learner) == before);
  }

  // A learner of config trained for 10 steps and saved; one of the same config that has moved
  // elsewhere loads the file and becomes it; the same batches then give both the same updates,
  // statistics and actions, to the bit.
  void expectResumesBitIdentically(const MpoConfig& config, const std::optional<MpoMirror>& mirror,
                                   unsigned data_seed) {
    const Bandit t = linearBandit();
    MpoLearner original(config, mirror);
    std::mt19937_64 data(data_seed);
    for (int step = 0; step < 10; ++step) original.update(testing::banditBatch(t, 32, data));
    original.act(Eigen::VectorXf::Constant(3, 0.3f), true);  // the acting stream moves too
    original.save(path_);
    MpoLearner resumed(config, mirror);
    resumed.update(testing::banditBatch(t, 32, data));
    resumed.load(path_);
    EXPECT_TRUE(fingerprint(resumed) == fingerprint(original));
    for (int step = 0; step < 12; ++step) {
      const TransitionBatch batch = testing::banditBatch(t, 32, data);
      const MpoStatistics a = original.update(batch), b = resumed.update(batch);
      EXPECT_EQ(a.critic_loss, b.critic_loss);
      EXPECT_EQ(a.policy_loss, b.policy_loss);
      EXPECT_EQ(a.temperature, b.temperature);
      EXPECT_EQ(a.mirror_loss, b.mirror_loss);
      EXPECT_EQ(a.reset, b.reset);
      EXPECT_TRUE(original.act(batch.observation.col(0), true) == resumed.act(batch.observation.col(0), true));
    }
    EXPECT_TRUE(fingerprint(resumed) == fingerprint(original));
    EXPECT_EQ(resumed.steps(), 22);
  }

  std::string path_;
  MpoConfig config_;
};

TEST_F(CheckpointTest, ResumedLearnerContinuesBitIdentically) { expectResumesBitIdentically(config_, std::nullopt, 31); }

// Saved after 10 steps, just before a reset (period 10: it follows the step from step 10, and the
// one from step 20 in the continued run): the resumed learner resets at the same steps and draws
// the same layers, the two last layers of both networks here.
TEST_F(CheckpointTest, ResumedLearnerResetsAtTheSameStepsBitIdentically) {
  MpoConfig config = config_;
  config.reset_period = 10;
  config.reset_layers = 2;
  expectResumesBitIdentically(config, std::nullopt, 33);
}

// Each condition that needs the mirror resumes bit-identically, and its file is refused by a learner of another
// condition, naming the switch: the condition is part of the config listing.
TEST_F(CheckpointTest, EveryConditionResumesBitIdenticallyAndIsPartOfTheConfig) {
  using quadruped_symmetry::SignedPermutation;
  // Observation (x1, x2, y) -> (x2, x1, -y), action (a1, a2) -> (a2, a1).
  const MpoMirror mirror{SignedPermutation({1, 0, 2}, {1, 1, -1}), SignedPermutation({1, 0}, {1, 1})};
  struct Case {
    const char* name;
    Condition condition;
    const char* listed;
  };
  for (const Case& c : {Case{"augmented", Condition::kAugmented, "augmentation=1"},
                        Case{"mirror_loss", Condition::kMirrorLoss, "mirror_loss=1"},
                        Case{"equivariant", Condition::kEquivariant, "equivariant=1"}}) {
    SCOPED_TRACE(c.name);
    MpoConfig config = config_;
    config.condition = c.condition;
    config.mirror_loss_weight = 2.0f;  // listed in every condition once away from its default
    expectResumesBitIdentically(config, mirror, 41);
    // Another condition (here the normal one, with the same weight) refuses the file by the switch.
    MpoConfig normal_config = config_;
    normal_config.mirror_loss_weight = 2.0f;
    MpoLearner normal(normal_config, mirror);
    expectRefused(normal, c.listed);
  }
}

// A categorical critic (critic_atoms 51, a support around the bandit's negative rewards) resumes to
// the bit, plain and equivariant (the mirror averages its logits); a scalar learner refuses the file
// by the field.
TEST_F(CheckpointTest, CategoricalCriticResumesBitIdentically) {
  using quadruped_symmetry::SignedPermutation;
  const MpoMirror mirror{SignedPermutation({1, 0, 2}, {1, 1, -1}), SignedPermutation({1, 0}, {1, 1})};
  MpoConfig config = config_;
  config.critic_atoms = 51;
  config.critic_value_min = -10.0f;
  config.critic_value_max = 10.0f;
  expectResumesBitIdentically(config, std::nullopt, 43);
  MpoLearner scalar(config_);
  expectRefused(scalar, "critic_atoms=51");
  config.condition = Condition::kEquivariant;
  expectResumesBitIdentically(config, mirror, 44);
}

// observation_normalization: the normaliser set before each update (from the moments of every
// batch so far, as the agent sets the replay's) is saved with the learner; the resumed learner
// continues to the bit, in the normal condition and in the equivariant one (symmetrised moments).
// A learner without the option refuses the file by the field.
TEST_F(CheckpointTest, ObservationNormalizationResumesBitIdentically) {
  const Bandit t = linearBandit();
  const MpoMirror mirror{quadruped_symmetry::SignedPermutation({1, 0, 2}, {1, 1, -1}),
                         quadruped_symmetry::SignedPermutation({1, 0}, {1, 1})};
  for (Condition condition : {Condition::kNormal, Condition::kEquivariant}) {
    SCOPED_TRACE(toString(condition));
    MpoConfig config = config_;
    config.observation_normalization = true;
    config.condition = condition;
    MpoLearner original(config, mirror);
    ObservationMoments moments(t.observation_dim);
    std::mt19937_64 data(51);
    auto step = [&](MpoLearner& learner, const TransitionBatch& batch) {
      learner.setObservationMoments(moments);
      return learner.update(batch);
    };
    // Observations moved off zero and scaled, so that the normaliser does something.
    auto nextBatch = [&]() {
      TransitionBatch batch = testing::banditBatch(t, 32, data);
      batch.observation = (batch.observation.array() * 3.0f + 1.5f).matrix();
      batch.next_observation = (batch.next_observation.array() * 3.0f + 1.5f).matrix();
      for (Eigen::Index j = 0; j < batch.observation.cols(); ++j) moments.add(batch.observation.col(j));
      return batch;
    };
    original.save(path_);  // before the first update: the identity is saved as such
    MpoLearner fresh(config, mirror);
    fresh.load(path_);
    EXPECT_TRUE(fresh.observationNormalizer().isIdentity());
    for (int k = 0; k < 10; ++k) step(original, nextBatch());
    EXPECT_FALSE(original.observationNormalizer().isIdentity());
    original.save(path_);
    MpoLearner resumed(config, mirror);
    resumed.load(path_);
    EXPECT_TRUE(fingerprint(resumed) == fingerprint(original));
    EXPECT_TRUE(resumed.observationNormalizer().shift() == original.observationNormalizer().shift());
    EXPECT_TRUE(resumed.observationNormalizer().scale() == original.observationNormalizer().scale());
    EXPECT_TRUE(resumed.targetCritic().observationNormalizer().scale() == original.observationNormalizer().scale());
    const Eigen::VectorXf probe = Eigen::VectorXf::Constant(3, 0.3f);
    EXPECT_TRUE(original.act(probe, false) == resumed.act(probe, false));
    for (int k = 0; k < 8; ++k) {
      const TransitionBatch batch = nextBatch();
      const MpoStatistics a = step(original, batch), b = step(resumed, batch);
      EXPECT_EQ(a.critic_loss, b.critic_loss);
      EXPECT_EQ(a.policy_loss, b.policy_loss);
    }
    EXPECT_TRUE(fingerprint(resumed) == fingerprint(original));
    if (condition == Condition::kEquivariant) {
      // Still exactly equivariant under the symmetrised normaliser (up to float rounding of the mean).
      EXPECT_LT(original.mirrorError(nextBatch().observation, mirror), 1e-5f);
    }
    MpoConfig off = config;
    off.observation_normalization = false;
    MpoLearner plain(off, mirror);
    expectRefused(plain, "observation_normalization=1");
    EXPECT_THROW(plain.setObservationMoments(moments), std::logic_error);
  }
}

TEST_F(CheckpointTest, CorruptTruncatedForeignAndMissingFilesAreRefused) {
  const Bandit t = linearBandit();
  MpoLearner learner(config_);
  std::mt19937_64 data(32);
  learner.update(testing::banditBatch(t, 16, data));
  learner.save(path_);
  const std::string good = quadruped_common::readWholeFile(path_);
  MpoLearner other(config_);
  other.update(testing::banditBatch(t, 16, data));
  other.update(testing::banditBatch(t, 16, data));

  std::string bytes = good;
  bytes[bytes.size() / 2] ^= 0x10;
  quadruped_common::writeFileAtomically(path_, bytes);
  expectRefused(other, "CRC-32 mismatch");

  quadruped_common::writeFileAtomically(path_, good.substr(0, good.size() - 100));
  expectRefused(other, "truncated");
  quadruped_common::writeFileAtomically(path_, good.substr(0, 10));
  expectRefused(other, "truncated");

  bytes = good;
  bytes[8] = 9;  // version field
  quadruped_common::writeFileAtomically(path_, bytes);
  expectRefused(other, "format version 9");

  bytes = good;
  bytes[0] = 'X';
  quadruped_common::writeFileAtomically(path_, bytes);
  expectRefused(other, "bad magic");

  // Another network size: refused by the config listing, naming the field.
  MpoConfig wider = config_;
  wider.policy_layers = {48, 32};
  MpoLearner foreign(wider);
  foreign.save(path_);
  expectRefused(other, "policy_layers=48,32");

  // A consistent file (valid CRC) whose config matches but whose payload is short of a field.
  bytes = good;
  const std::string cut = bytes.substr(0, bytes.size() - 4 - 8);  // drop the last 8 payload bytes
  std::string reframed = cut;
  std::uint64_t payload = 0;
  std::memcpy(&payload, reframed.data() + 16, 8);
  payload -= 8;
  std::memcpy(&reframed[16], &payload, 8);
  const std::uint32_t crc = quadruped_common::crc32(reframed.data(), reframed.size());
  reframed.append(reinterpret_cast<const char*>(&crc), 4);
  quadruped_common::writeFileAtomically(path_, reframed);
  expectRefused(other, "payload ends inside actor random state");

  // Consistent framing around numbers no learner saves: a NaN parameter, a negative step count.
  auto reframe = [&](std::string b) {
    const std::uint32_t c = quadruped_common::crc32(b.data(), b.size() - 4);
    std::memcpy(&b[b.size() - 4], &c, 4);
    return b;
  };
  bytes = good;
  const std::string listing = describe(config_);
  // The policy vector follows the listing (8-byte length + text), three counts and its own length.
  const std::size_t policy_at = 24 + 8 + listing.size() + 3 * 8 + 8;
  const float nan = std::nanf("");
  std::memcpy(&bytes[policy_at + 4 * 5], &nan, 4);
  quadruped_common::writeFileAtomically(path_, reframe(bytes));
  expectRefused(other, "policy holds non-finite values");
  bytes = good;
  // steps follows the networks (policy, target, critic, target), three Adam states and the duals.
  const std::size_t p = learner.policyParameters().size(), c = learner.critic().network().parameters().size();
  const std::size_t d = learner.rawDuals().size();
  auto vector_bytes = [](std::size_t n) { return 8 + 4 * n; };
  const std::size_t steps_at = policy_at - 8 + 2 * vector_bytes(p) + 2 * vector_bytes(c) + (8 + 2 * vector_bytes(p)) +
                               (8 + 2 * vector_bytes(c)) + (8 + 2 * vector_bytes(d)) + vector_bytes(d);
  const std::int64_t negative = -3;
  std::memcpy(&bytes[steps_at], &negative, 8);
  quadruped_common::writeFileAtomically(path_, reframe(bytes));
  expectRefused(other, "steps is -3, negative");

  std::remove(path_.c_str());
  expectRefused(other, path_);

  // The good file still loads.
  quadruped_common::writeFileAtomically(path_, good);
  other.load(path_);
  EXPECT_TRUE(fingerprint(other) == fingerprint(learner));
}

}  // namespace
}  // namespace quadruped_mpo
