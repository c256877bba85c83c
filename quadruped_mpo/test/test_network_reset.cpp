// Periodic resets of the last layers (network_reset.h): the Mlp's reinitialisation of its last
// layers, the Adam moments it forgets, and the learner's schedule: which layers change and which
// do not at a reset step, the targets left alone, nothing drawn when off.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <random>
#include <string>
#include <tuple>

#include "quadruped_mpo/core/mlp.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_mpo/core/network_reset.h"
#include "toy_tasks.h"

namespace quadruped_mpo {
namespace {

using testing::Bandit;
using testing::banditBatch;
using testing::linearBandit;
using testing::smallConfig;

// Layers [first, numLinear()) hold initialize()'s values: biases 0, weights inside the uniform
// bound and spread over it, the LayerNorms of those layers at gain 1 and offset 0.
void expectInitialised(const Mlp<float>& net, int first, float hidden_scale, float output_scale) {
  const Eigen::VectorXf& p = net.parameters();
  for (int l = first; l < net.numLinear(); ++l) {
    SCOPED_TRACE("layer " + std::to_string(l));
    const bool output = l == net.numLinear() - 1;
    const auto w = net.weight(p, l);
    const double variance = output ? double(output_scale) / w.cols() : double(hidden_scale) / w.rows();
    const double limit = std::sqrt(3.0 * variance);
    EXPECT_TRUE(net.bias(p, l).isZero(0.0f));
    EXPECT_LE(w.cwiseAbs().maxCoeff(), limit * (1 + 1e-6));
    EXPECT_GT(w.cwiseAbs().maxCoeff(), 0.5 * limit);
    // The sample variance of the uniform draw near its target (>= 64 weights per layer here).
    EXPECT_NEAR(w.cast<double>().squaredNorm() / w.size(), variance, 0.45 * variance);
  }
  // Layer 0's LayerNorm when layer 0 is reset (a hidden one's: the test below).
  if (first == 0) {
    EXPECT_TRUE(net.gain(p).isOnes(0.0f));
    EXPECT_TRUE(net.offset(p).isZero(0.0f));
  }
}

TEST(NetworkReset, MlpReinitialisesOnlyItsLastLayersWithTheInitialisationsScheme) {
  for (bool layer_norm : {false, true}) {
    for (int layers = 1; layers <= 3; ++layers) {
      SCOPED_TRACE(std::string(layer_norm ? "hidden LayerNorm, " : "") + std::to_string(layers) + " layers");
      Mlp<float> net(5, {64, 48}, 6, layer_norm);
      std::mt19937_64 rng(3);
      net.initialize(rng, 0.333f, 0.5f);
      net.parameters() += Eigen::VectorXf::Constant(net.numParameters(), 0.25f);  // as if trained
      const Eigen::VectorXf before = net.parameters();
      net.reinitializeLastLayers(rng, layers, 0.333f, 0.5f);
      const int first = net.numLinear() - layers;
      const Eigen::Index at = net.layerOffset(first);
      // The earlier layers (with their LayerNorms) untouched, every reset weight drawn afresh.
      EXPECT_TRUE(net.parameters().head(at) == before.head(at));
      for (int l = first; l < net.numLinear(); ++l) {
        EXPECT_TRUE((net.weight(net.parameters(), l).array() != net.weight(before, l).array()).all());
      }
      expectInitialised(net, first, 0.333f, 0.5f);
      // What the reset layers hold beside weights and biases is LayerNorms: half gains at 1, half
      // offsets at 0 (layer 0's when it is reset, a hidden layer's with hidden_layer_norm).
      const Eigen::VectorXf& p = net.parameters();
      Eigen::Array<bool, Eigen::Dynamic, 1> norm = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(p.size(), false);
      norm.tail(p.size() - at).setConstant(true);
      for (int l = first; l < net.numLinear(); ++l) {
        norm.segment(net.weight(p, l).data() - p.data(), net.weight(p, l).size()).setConstant(false);
        norm.segment(net.bias(p, l).data() - p.data(), net.bias(p, l).size()).setConstant(false);
      }
      int gains = 0, offsets = 0;
      for (Eigen::Index i = 0; i < p.size(); ++i) {
        gains += norm(i) && p(i) == 1.0f;
        offsets += norm(i) && p(i) == 0.0f;
      }
      const int expected = (layers == 3 ? 64 : 0) + (layer_norm && layers >= 2 ? 48 : 0);
      EXPECT_EQ(gains, expected);
      EXPECT_EQ(offsets, expected);
      EXPECT_EQ(norm.count(), 2 * expected);
    }
  }
  // initialize() is the reset of every layer: the same draws, the same bits.
  Mlp<float> a(5, {64, 48}, 6, true), b(5, {64, 48}, 6, true);
  std::mt19937_64 rng_a(9), rng_b(9);
  a.initialize(rng_a, 0.333f, 1e-4f);
  b.parameters().setConstant(0.5f);
  b.reinitializeLastLayers(rng_b, b.numLinear(), 0.333f, 1e-4f);
  EXPECT_TRUE(a.parameters() == b.parameters());
  EXPECT_EQ(rng_a(), rng_b());
  EXPECT_THROW(a.reinitializeLastLayers(rng_a, 0, 0.333f, 1e-4f), std::invalid_argument);
  EXPECT_THROW(a.reinitializeLastLayers(rng_a, 4, 0.333f, 1e-4f), std::invalid_argument);
}

TEST(NetworkReset, ResetLastLayersZeroesOnlyTheirAdamMoments) {
  Mlp<float> net(4, {16, 8}, 3);
  std::mt19937_64 rng(5);
  net.initialize(rng, 0.333f, 0.5f);
  AdamState adam(net.numParameters());
  adam.first_moment.setConstant(0.3f);
  adam.second_moment.setConstant(0.2f);
  adam.steps = 11;
  resetLastLayers(net, adam, rng, 2, 0.333f, 0.5f);
  const Eigen::Index at = net.layerOffset(1), tail = net.numParameters() - at;
  EXPECT_TRUE(adam.first_moment.head(at).isConstant(0.3f, 0.0f));
  EXPECT_TRUE(adam.second_moment.head(at).isConstant(0.2f, 0.0f));
  EXPECT_TRUE(adam.first_moment.tail(tail).isZero(0.0f));
  EXPECT_TRUE(adam.second_moment.tail(tail).isZero(0.0f));
  EXPECT_EQ(adam.steps, 11);
  AdamState wrong(net.numParameters() + 1);
  EXPECT_THROW(resetLastLayers(net, wrong, rng, 1, 0.333f, 0.5f), std::invalid_argument);
  EXPECT_FALSE(resetFollowsStep(0, 5));
  EXPECT_TRUE(resetFollowsStep(10, 5));
  EXPECT_FALSE(resetFollowsStep(11, 5));
  EXPECT_FALSE(resetFollowsStep(10, 0));
}

// steps updates of every learner on the same batches, none of them followed by a reset.
void updateWithoutResets(const Bandit& task, std::mt19937_64& data, int steps, std::initializer_list<MpoLearner*> learners) {
  for (int step = 0; step < steps; ++step) {
    const TransitionBatch batch = banditBatch(task, 32, data);
    for (MpoLearner* learner : learners) EXPECT_FALSE(learner->update(batch).reset);
  }
}

// Expects the entries [first, end) of a and b to differ somewhere and [0, first) to be equal.
void expectSameHead(const Eigen::VectorXf& a, const Eigen::VectorXf& b, Eigen::Index first) {
  EXPECT_TRUE(a.head(first) == b.head(first));
  EXPECT_FALSE(a.tail(a.size() - first) == b.tail(b.size() - first));
}

// Against a learner that never resets, fed the same batches: the step from step 5 is followed by a
// reset (period 5, targets copied before it); after it only the reset layers and their moments
// differ, the targets are the same, the reset layers hold the initialisation and the policy is
// back at mean ~0 and the initial stddev.
TEST(NetworkReset, TheLearnerResetsOnlyTheLastLayersOfTheOnlineNetworks) {
  testing::singleThread();
  const Bandit task = linearBandit();
  for (int layers = 1; layers <= 2; ++layers) {
    SCOPED_TRACE(std::to_string(layers) + " layers");
    MpoConfig config = smallConfig(task);
    config.target_update_period = 5;
    config.critic_layer_norm = layers == 2;
    MpoLearner plain(config);
    config.reset_period = 5;
    config.reset_layers = layers;
    MpoLearner resetting(config);
    std::mt19937_64 data(21);
    updateWithoutResets(task, data, 5, {&plain, &resetting});
    EXPECT_TRUE(resetting.policyParameters() == plain.policyParameters());
    const Eigen::VectorXf policy_before = resetting.policyParameters();
    const Eigen::VectorXf critic_before = resetting.critic().network().parameters();
    const TransitionBatch batch = banditBatch(task, 32, data);
    plain.update(batch);
    EXPECT_TRUE(resetting.update(batch).reset);

    const Mlp<float>& policy = resetting.policy().network();
    const Mlp<float>& critic = resetting.critic().network();
    const Eigen::Index policy_at = policy.layerOffset(policy.numLinear() - layers);
    const Eigen::Index critic_at = critic.layerOffset(critic.numLinear() - layers);
    expectSameHead(resetting.policyParameters(), plain.policyParameters(), policy_at);
    expectSameHead(critic.parameters(), plain.critic().network().parameters(), critic_at);
    EXPECT_FALSE(resetting.policyParameters().tail(policy.numParameters() - policy_at) ==
                 policy_before.tail(policy.numParameters() - policy_at));
    EXPECT_FALSE(critic.parameters().tail(critic.numParameters() - critic_at) ==
                 critic_before.tail(critic.numParameters() - critic_at));
    expectInitialised(policy, policy.numLinear() - layers, config.init_scale, config.output_init_scale);
    expectInitialised(critic, critic.numLinear() - layers, config.init_scale, config.output_init_scale);
    // The targets: copied before this step in both, not reset.
    EXPECT_TRUE(resetting.targetPolicy().network().parameters() == plain.targetPolicy().network().parameters());
    EXPECT_TRUE(resetting.targetCritic().network().parameters() == plain.targetCritic().network().parameters());
    EXPECT_TRUE(resetting.targetPolicy().network().parameters() == policy_before);
    // The Adam moments: zero for the reset layers, the plain learner's for the others.
    for (const auto& [mine, theirs, at] :
         {std::make_tuple(&resetting.policyAdam(), &plain.policyAdam(), policy_at),
          std::make_tuple(&resetting.criticAdam(), &plain.criticAdam(), critic_at)}) {
      const Eigen::Index tail = mine->first_moment.size() - at;
      EXPECT_TRUE(mine->first_moment.head(at) == theirs->first_moment.head(at));
      EXPECT_TRUE(mine->second_moment.head(at) == theirs->second_moment.head(at));
      EXPECT_TRUE(mine->first_moment.tail(tail).isZero(0.0f));
      EXPECT_TRUE(mine->second_moment.tail(tail).isZero(0.0f));
      EXPECT_EQ(mine->steps, theirs->steps);
    }
    // The policy's output layer afresh: mean ~0, stddev the initial one.
    GaussianPolicy<float>::Workspace ws;
    resetting.policy().forward(ws, batch.observation);
    EXPECT_LT(ws.mean.cwiseAbs().maxCoeff(), 0.05f);
    EXPECT_NEAR(ws.stddev.mean(), config.init_stddev, 0.01f);
    // Next reset after the step from step 10, not before.
    updateWithoutResets(task, data, 4, {&resetting});
    EXPECT_TRUE(resetting.update(banditBatch(task, 32, data)).reset);
    EXPECT_EQ(resetting.steps(), 11);
  }
}

// Period 0 (the default) never resets and draws nothing: whatever reset_layers, the learner is the
// default one to the bit, as is one whose period is never reached.
TEST(NetworkReset, PeriodZeroChangesNothing) {
  testing::singleThread();
  const Bandit task = linearBandit();
  MpoConfig config = smallConfig(task);
  config.target_update_period = 4;
  MpoLearner plain(config);
  config.reset_layers = 2;
  MpoLearner off(config);
  config.reset_period = 1000;
  MpoLearner far(config);
  std::mt19937_64 data(23);
  updateWithoutResets(task, data, 30, {&plain, &off, &far});
  for (const MpoLearner* other : {&off, &far}) {
    EXPECT_TRUE(other->policyParameters() == plain.policyParameters());
    EXPECT_TRUE(other->critic().network().parameters() == plain.critic().network().parameters());
    EXPECT_TRUE(other->policyAdam().first_moment == plain.policyAdam().first_moment);
    EXPECT_TRUE(other->criticAdam().second_moment == plain.criticAdam().second_moment);
  }
}

}  // namespace
}  // namespace quadruped_mpo
