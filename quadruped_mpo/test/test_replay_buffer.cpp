// The FIFO replay: eviction order, lazy storage, uniform seeded sampling, refusals, checkpoint blobs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_common/crc32.h"
#include "quadruped_mpo/core/replay_buffer.h"
#include "replay_test_helpers.h"

namespace quadruped_mpo {
namespace {

constexpr int kObs = 3;
constexpr int kAct = 2;

// Every field of transition i carries i, so a sampled column can be checked for consistency.
Eigen::VectorXf obsOf(int i) { return Eigen::Vector3f(i, i + 0.25f, -i); }
Eigen::VectorXf actOf(int i) { return Eigen::Vector2f(0.5f * i, -0.5f * i); }
Eigen::VectorXf nextOf(int i) { return Eigen::Vector3f(i + 1, i + 1.25f, -i - 1); }
float rewardOf(int i) { return static_cast<float>(i); }
float discountOf(int i) { return (i % 3 == 0) ? 0.0f : 0.99f; }

void addIndexed(ReplayBuffer* replay, int i) {
  replay->add(obsOf(i), actOf(i), rewardOf(i), discountOf(i), nextOf(i));
}

ReplayBufferConfig smallConfig(int64_t capacity, int64_t chunk_size) {
  ReplayBufferConfig config;
  config.capacity = capacity;
  config.chunk_size = chunk_size;
  config.min_size = 2;
  return config;
}

void expectTransitionIs(const Transition& t, int i) {
  EXPECT_TRUE(t.observation.isApprox(obsOf(i))) << "index " << i;
  EXPECT_TRUE(t.action.isApprox(actOf(i))) << "index " << i;
  EXPECT_EQ(t.reward, rewardOf(i));
  EXPECT_EQ(t.discount, discountOf(i));
  EXPECT_TRUE(t.next_observation.isApprox(nextOf(i))) << "index " << i;
}

TEST(ReplayBufferConfig, DefaultsAreTheReferenceFigures) {
  ReplayBufferConfig config;
  EXPECT_EQ(config.capacity, 1000000);
  EXPECT_EQ(config.min_size, 1000);
  EXPECT_NO_THROW(config.validate());
}

TEST(ReplayBufferConfig, ValidateNamesTheBadField) {
  ReplayBufferConfig config;
  config.capacity = 0;
  expectInvalidArgument([&] { config.validate(); }, "capacity");
  config = ReplayBufferConfig();
  config.min_size = -1;
  expectInvalidArgument([&] { config.validate(); }, "min_size");
  config = ReplayBufferConfig();
  config.chunk_size = 0;
  expectInvalidArgument([&] { config.validate(); }, "chunk_size");
  expectInvalidArgument([] { ReplayBuffer(0, kAct); }, "observation_size");
  expectInvalidArgument([] { ReplayBuffer(kObs, 0); }, "action_size");
}

TEST(ReplayBuffer, KeepsInsertionOrderBeforeItIsFull) {
  ReplayBuffer replay(kObs, kAct, smallConfig(10, 4));
  for (int i = 0; i < 6; ++i) addIndexed(&replay, i);
  ASSERT_EQ(replay.size(), 6);
  for (int i = 0; i < 6; ++i) expectTransitionIs(replay.at(i), i);
  EXPECT_THROW(replay.at(6), std::out_of_range);
  EXPECT_THROW(replay.at(-1), std::out_of_range);
}

TEST(ReplayBuffer, EvictsTheOldestFirstAtCapacity) {
  // Capacity 5 in chunks of 2: the last chunk is a partial one.
  ReplayBuffer replay(kObs, kAct, smallConfig(5, 2));
  for (int i = 0; i < 12; ++i) {
    addIndexed(&replay, i);
    EXPECT_EQ(replay.size(), std::min(i + 1, 5));
  }
  EXPECT_EQ(replay.capacity(), 5);
  EXPECT_EQ(replay.totalAdded(), 12);
  // 0..6 are gone, 7..11 remain oldest first.
  for (int i = 0; i < 5; ++i) expectTransitionIs(replay.at(i), 7 + i);
}

TEST(ReplayBuffer, AllocatesStorageChunkByChunk) {
  ReplayBuffer replay(kObs, kAct);  // the 1e6 default
  EXPECT_EQ(replay.allocatedTransitions(), 0);
  addIndexed(&replay, 0);
  EXPECT_EQ(replay.allocatedTransitions(), replay.config().chunk_size);
  EXPECT_LT(replay.allocatedTransitions(), replay.capacity());
  // A buffer smaller than a chunk allocates just its capacity.
  ReplayBuffer tiny(kObs, kAct, smallConfig(3, 16384));
  addIndexed(&tiny, 0);
  EXPECT_EQ(tiny.allocatedTransitions(), 3);
}

TEST(ReplayBuffer, ReadyAtMinSize) {
  ReplayBuffer replay(kObs, kAct, smallConfig(10, 4));
  EXPECT_FALSE(replay.ready());
  addIndexed(&replay, 0);
  EXPECT_FALSE(replay.ready());
  EXPECT_TRUE(replay.ready(1));
  addIndexed(&replay, 1);
  EXPECT_TRUE(replay.ready());
  EXPECT_FALSE(replay.ready(3));
}

TEST(ReplayBuffer, ClearEmptiesButKeepsWorking) {
  ReplayBuffer replay(kObs, kAct, smallConfig(4, 4));
  for (int i = 0; i < 6; ++i) addIndexed(&replay, i);
  replay.clear();
  EXPECT_EQ(replay.size(), 0);
  EXPECT_EQ(replay.totalAdded(), 0);
  addIndexed(&replay, 42);
  ASSERT_EQ(replay.size(), 1);
  expectTransitionIs(replay.at(0), 42);
}

TEST(ReplayBuffer, SampledColumnsAreWholeStoredTransitions) {
  ReplayBuffer replay(kObs, kAct, smallConfig(8, 3));
  for (int i = 0; i < 13; ++i) addIndexed(&replay, i);  // wrapped: 5..12 stored
  std::mt19937_64 rng(7);
  TransitionBatch batch;
  replay.sample(&batch, 64, rng);
  ASSERT_EQ(batch.size(), 64);
  ASSERT_EQ(batch.observation.rows(), kObs);
  ASSERT_EQ(batch.action.rows(), kAct);
  ASSERT_EQ(batch.next_observation.rows(), kObs);
  for (int j = 0; j < batch.size(); ++j) {
    const int i = static_cast<int>(batch.reward[j]);
    ASSERT_GE(i, 5);
    ASSERT_LE(i, 12);
    EXPECT_TRUE(batch.observation.col(j).isApprox(obsOf(i)));
    EXPECT_TRUE(batch.action.col(j).isApprox(actOf(i)));
    EXPECT_EQ(batch.discount[j], discountOf(i));
    EXPECT_TRUE(batch.next_observation.col(j).isApprox(nextOf(i)));
  }
}

TEST(ReplayBuffer, SamplesUniformlyOverEveryStoredTransition) {
  // 50 stored after wrapping (20..69); 51200 draws, 1024 expected per index, sd about 32.
  const int capacity = 50;
  ReplayBuffer replay(kObs, kAct, smallConfig(capacity, 16));
  for (int i = 0; i < 70; ++i) addIndexed(&replay, i);
  std::mt19937_64 rng(12345);
  TransitionBatch batch;
  std::vector<int> counts(70, 0);
  const int batches = 200, batch_size = 256;
  for (int b = 0; b < batches; ++b) {
    replay.sample(&batch, batch_size, rng);
    for (int j = 0; j < batch_size; ++j) ++counts[static_cast<int>(batch.reward[j])];
  }
  const double expected = static_cast<double>(batches) * batch_size / capacity;
  double chi2 = 0.0;
  for (int i = 0; i < 70; ++i) {
    if (i < 20) {
      EXPECT_EQ(counts[i], 0) << "evicted index " << i << " was sampled";
      continue;
    }
    EXPECT_GT(counts[i], 0) << "index " << i << " never sampled";
    // Six standard deviations: a loose bound that a working sampler essentially never breaks.
    EXPECT_NEAR(counts[i], expected, 6.0 * std::sqrt(expected)) << "index " << i;
    chi2 += (counts[i] - expected) * (counts[i] - expected) / expected;
  }
  // 49 degrees of freedom: mean 49, P(chi2 > 100) is about 2e-5.
  EXPECT_LT(chi2, 100.0);
}

TEST(ReplayBuffer, SameSeedSameBatch) {
  ReplayBuffer replay(kObs, kAct, smallConfig(100, 32));
  for (int i = 0; i < 100; ++i) addIndexed(&replay, i);
  std::mt19937_64 a(99), b(99), c(100);
  TransitionBatch ba, bb, bc;
  replay.sample(&ba, 32, a);
  replay.sample(&bb, 32, b);
  replay.sample(&bc, 32, c);
  EXPECT_EQ(ba.reward, bb.reward);
  EXPECT_EQ(ba.observation, bb.observation);
  EXPECT_EQ(ba.next_observation, bb.next_observation);
  EXPECT_NE(ba.reward, bc.reward);
}

TEST(ReplayBuffer, ReusedBatchIsNotReallocated) {
  ReplayBuffer replay(kObs, kAct, smallConfig(20, 8));
  for (int i = 0; i < 20; ++i) addIndexed(&replay, i);
  std::mt19937_64 rng(1);
  TransitionBatch batch;
  replay.sample(&batch, 16, rng);
  const float* observation = batch.observation.data();
  const float* action = batch.action.data();
  const float* reward = batch.reward.data();
  const float* discount = batch.discount.data();
  const float* next_observation = batch.next_observation.data();
  const Eigen::VectorXf first_rewards = batch.reward;
  replay.sample(&batch, 16, rng);
  EXPECT_EQ(batch.observation.data(), observation);
  EXPECT_EQ(batch.action.data(), action);
  EXPECT_EQ(batch.reward.data(), reward);
  EXPECT_EQ(batch.discount.data(), discount);
  EXPECT_EQ(batch.next_observation.data(), next_observation);
  EXPECT_NE(batch.reward, first_rewards);  // it did draw again
  // A different size reshapes the batch.
  replay.sample(&batch, 5, rng);
  EXPECT_EQ(batch.size(), 5);
  EXPECT_EQ(batch.reward.size(), 5);
}

TEST(ReplayBuffer, SampleRefusesEmptyReplayAndBadBatchSize) {
  ReplayBuffer replay(kObs, kAct, smallConfig(4, 4));
  std::mt19937_64 rng(1);
  TransitionBatch batch;
  EXPECT_THROW(replay.sample(&batch, 4, rng), std::logic_error);
  addIndexed(&replay, 0);
  expectInvalidArgument([&] { replay.sample(&batch, 0, rng); }, "batch_size");
}

TEST(ReplayBuffer, RefusesBadInputNamingTheFieldAndKeepsItsContents) {
  ReplayBuffer replay(kObs, kAct, smallConfig(4, 4));
  addIndexed(&replay, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  Eigen::VectorXf bad_obs = obsOf(2);
  bad_obs[1] = nan;
  Eigen::VectorXf bad_act = actOf(2);
  bad_act[0] = -inf;
  expectInvalidArgument([&] { replay.add(Eigen::Vector2f(1, 2), actOf(2), 0, 1, nextOf(2)); }, "observation has 2");
  expectInvalidArgument([&] { replay.add(bad_obs, actOf(2), 0, 1, nextOf(2)); }, "observation[1]");
  expectInvalidArgument([&] { replay.add(obsOf(2), Eigen::Vector3f(1, 2, 3), 0, 1, nextOf(2)); }, "action has 3");
  expectInvalidArgument([&] { replay.add(obsOf(2), bad_act, 0, 1, nextOf(2)); }, "action[0]");
  expectInvalidArgument([&] { replay.add(obsOf(2), actOf(2), nan, 1, nextOf(2)); }, "reward");
  expectInvalidArgument([&] { replay.add(obsOf(2), actOf(2), 0, -0.1f, nextOf(2)); }, "discount");
  expectInvalidArgument([&] { replay.add(obsOf(2), actOf(2), 0, nan, nextOf(2)); }, "discount");
  expectInvalidArgument([&] { replay.add(obsOf(2), actOf(2), 0, 1, bad_obs); }, "next_observation[1]");
  ASSERT_EQ(replay.size(), 1);
  EXPECT_EQ(replay.totalAdded(), 1);
  expectTransitionIs(replay.at(0), 1);
}

TEST(ReplayBuffer, SerializeRoundTripKeepsOrderAndCounter) {
  ReplayBuffer source(kObs, kAct, smallConfig(7, 3));
  for (int i = 0; i < 10; ++i) addIndexed(&source, i);  // wrapped: 3..9
  const std::string blob = source.serialize();
  // A larger buffer with other chunks reads it back the same.
  ReplayBuffer target(kObs, kAct, smallConfig(9, 4));
  addIndexed(&target, 100);
  target.deserialize(blob);
  ASSERT_EQ(target.size(), 7);
  EXPECT_EQ(target.totalAdded(), 10);
  for (int i = 0; i < 7; ++i) expectTransitionIs(target.at(i), 3 + i);
  // It goes on as a FIFO from there: two more fill it, the third evicts 3.
  for (int i = 10; i < 13; ++i) addIndexed(&target, i);
  ASSERT_EQ(target.size(), 9);
  for (int i = 0; i < 9; ++i) expectTransitionIs(target.at(i), 4 + i);
  // The same seed samples the same from the original and its copy of equal capacity.
  ReplayBuffer same(kObs, kAct, smallConfig(7, 2));
  same.deserialize(blob);
  std::mt19937_64 a(5), b(5);
  TransitionBatch ba, bb;
  source.sample(&ba, 20, a);
  same.sample(&bb, 20, b);
  EXPECT_EQ(ba.reward, bb.reward);
  EXPECT_EQ(ba.observation, bb.observation);
}

TEST(ReplayBuffer, SerializeToAppendsTheBlobOfTheSizeItSays) {
  ReplayBuffer source(kObs, kAct, smallConfig(7, 3));
  for (int i = 0; i < 10; ++i) addIndexed(&source, i);
  const std::string blob = source.serialize();
  EXPECT_EQ(blob.size(), source.serializedSize());
  // After what a checkpoint holds before it, byte for byte the blob, its CRC its own.
  std::string out = "checkpoint head";
  out.reserve(out.size() + source.serializedSize());
  const char* const storage = out.data();
  source.serializeTo(&out);
  EXPECT_EQ(out.data(), storage) << "serializeTo grew a buffer sized for it";
  ASSERT_EQ(out.size(), 15 + blob.size());
  EXPECT_EQ(out.substr(0, 15), "checkpoint head");
  EXPECT_EQ(out.substr(15), blob);
  ReplayBuffer target(kObs, kAct, smallConfig(7, 3));
  target.deserialize(out.substr(15));
  ASSERT_EQ(target.size(), 7);
  for (int i = 0; i < 7; ++i) expectTransitionIs(target.at(i), 3 + i);
  ReplayBuffer empty(kObs, kAct, smallConfig(7, 3));
  EXPECT_EQ(empty.serialize().size(), empty.serializedSize());
}

TEST(ReplayBuffer, SerializeRoundTripOfAnEmptyBuffer) {
  ReplayBuffer source(kObs, kAct, smallConfig(7, 3));
  ReplayBuffer target(kObs, kAct, smallConfig(7, 3));
  addIndexed(&target, 1);
  target.deserialize(source.serialize());
  EXPECT_EQ(target.size(), 0);
  EXPECT_EQ(target.totalAdded(), 0);
}

TEST(ReplayBuffer, DeserializeRefusesBadBlobsAndKeepsItsContents) {
  ReplayBuffer source(kObs, kAct, smallConfig(7, 3));
  for (int i = 0; i < 5; ++i) addIndexed(&source, i);
  const std::string blob = source.serialize();
  ReplayBuffer target(kObs, kAct, smallConfig(7, 3));
  addIndexed(&target, 50);
  addIndexed(&target, 51);

  std::string flipped = blob;
  flipped[blob.size() / 2] ^= 0x10;
  expectInvalidArgument([&] { target.deserialize(flipped); }, "CRC-32");
  expectInvalidArgument([&] { target.deserialize(blob.substr(0, blob.size() - 1)); }, "truncated");
  expectInvalidArgument([&] { target.deserialize(blob.substr(0, 10)); }, "truncated");
  expectInvalidArgument([&] { target.deserialize(blob + "x"); }, "trailing");
  expectInvalidArgument([&] { target.deserialize(std::string()); }, "truncated");
  std::string bad_magic = blob;
  bad_magic[0] = 'X';
  expectInvalidArgument([&] { target.deserialize(bad_magic); }, "magic");
  // Other sizes and a smaller capacity are refused before any record is read.
  ReplayBuffer other_obs(kObs + 1, kAct, smallConfig(7, 3));
  expectInvalidArgument([&] { other_obs.deserialize(blob); }, "observation_size");
  ReplayBuffer small(kObs, kAct, smallConfig(4, 3));
  expectInvalidArgument([&] { small.deserialize(blob); }, "capacity");

  // A NaN behind a valid checksum (a hand-made blob) is refused too: the first float of record 0
  // sits right after the 36-byte header.
  std::string nan_blob = blob;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan_blob[36], &nan, sizeof(float));
  const uint32_t crc = quadruped_common::crc32(nan_blob.data(), nan_blob.size() - 4);
  std::memcpy(&nan_blob[nan_blob.size() - 4], &crc, sizeof(crc));
  expectInvalidArgument([&] { target.deserialize(nan_blob); }, "record 0");

  ASSERT_EQ(target.size(), 2);
  EXPECT_EQ(target.totalAdded(), 2);
  expectTransitionIs(target.at(0), 50);
  expectTransitionIs(target.at(1), 51);
}

}  // namespace
}  // namespace quadruped_mpo
