// Small continuous tasks with known optima for the learner tests: contextual bandits (discount 0)
// with reward -||clip(a) - f(s)||^2, so the optimal policy mean is f(s).
#pragma once

#include <Eigen/Core>

#include <functional>
#include <random>

#include "quadruped_mpo/core/mpo_config.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_mpo/core/transition_batch.h"

namespace quadruped_mpo {
namespace testing {

struct Bandit {
  int observation_dim;
  int action_dim;
  std::function<Eigen::VectorXf(const Eigen::VectorXf&)> optimum;  // f(s)
  std::function<Eigen::VectorXf(std::mt19937_64&)> state;          // the state distribution
};

// Tiny products gain nothing from a second thread on a shared machine; the learner's results do
// not depend on the thread count.
inline void singleThread() { Eigen::setNbThreads(1); }

// Uniform in [lo, hi) from the engine's raw bits (the same on every standard library).
inline float uniform(std::mt19937_64& rng, float lo, float hi) {
  return lo + (hi - lo) * static_cast<float>((rng() >> 40) * 0x1.0p-24);
}

// A batch of random transitions: states from the task, uniformly random actions on [-1.2, 1.2]
// (some outside the box, for the penalty), bandit rewards, discount 0, independent next states.
inline TransitionBatch banditBatch(const Bandit& task, int batch, std::mt19937_64& rng) {
  TransitionBatch b;
  b.observation.resize(task.observation_dim, batch);
  b.next_observation.resize(task.observation_dim, batch);
  b.action.resize(task.action_dim, batch);
  b.reward.resize(batch);
  b.discount = Eigen::VectorXf::Zero(batch);
  for (int j = 0; j < batch; ++j) {
    b.observation.col(j) = task.state(rng);
    b.next_observation.col(j) = task.state(rng);
    for (int d = 0; d < task.action_dim; ++d) b.action(d, j) = uniform(rng, -1.2f, 1.2f);
    const Eigen::VectorXf clipped = b.action.col(j).cwiseMax(-1.0f).cwiseMin(1.0f);
    b.reward(j) = -(clipped - task.optimum(b.observation.col(j))).squaredNorm();
  }
  return b;
}

// Observation 3, action 2, a linear optimum with an offset, states uniform in [-1, 1]^3.
inline Bandit linearBandit() {
  Bandit task;
  task.observation_dim = 3;
  task.action_dim = 2;
  task.optimum = [](const Eigen::VectorXf& s) {
    Eigen::VectorXf a(2);
    a << 0.6f * s(0) - 0.3f * s(1), 0.5f * s(2) + 0.2f;
    return a;
  };
  task.state = [](std::mt19937_64& rng) {
    Eigen::VectorXf s(3);
    for (int i = 0; i < 3; ++i) s(i) = uniform(rng, -1.0f, 1.0f);
    return s;
  };
  return task;
}

// Observation (x1, x2, y) -> (x2, x1, -y), action (a1, a2, b) -> (a2, a1, -b).
inline MpoMirror swapMirror() {
  using quadruped_symmetry::SignedPermutation;
  return MpoMirror{SignedPermutation({1, 0, 2}, {1, 1, -1}), SignedPermutation({1, 0, 2}, {1, 1, -1})};
}

// An exactly symmetric bandit, f(M_s s) = M_a f(s), whose data only ever shows states with
// x1 > x2 and y > 0: the normal learner never sees a mirrored state, the augmented one does.
inline Bandit symmetricBandit() {
  Bandit task;
  task.observation_dim = 3;
  task.action_dim = 3;
  task.optimum = [](const Eigen::VectorXf& s) {
    Eigen::VectorXf a(3);
    a << 0.6f * s(0) - 0.3f * s(1), 0.6f * s(1) - 0.3f * s(0), 0.5f * s(2);
    return a;
  };
  task.state = [](std::mt19937_64& rng) {
    Eigen::VectorXf s(3);
    s(0) = uniform(rng, -1.0f, 1.0f);
    s(1) = uniform(rng, -1.0f, s(0));
    s(2) = uniform(rng, 0.0f, 1.0f);
    return s;
  };
  return task;
}

// Small networks and fast rates so a bandit is learnt in a few thousand steps (seconds).
inline MpoConfig smallConfig(const Bandit& task) {
  MpoConfig c;
  c.observation_dim = task.observation_dim;
  c.action_dim = task.action_dim;
  c.policy_layers = {32, 32};
  c.critic_layers = {64, 64};
  c.policy_learning_rate = 1e-3f;
  c.critic_learning_rate = 1e-3f;
  c.target_update_period = 20;
  // Acme's TF MPO initial duals (the reference's 10 / 10 / 1000 hold the policy for ~1e5 steps)
  // and a looser stddev bound, so the policy may move within a few thousand steps.
  c.init_log_temperature = 1.0f;
  c.init_log_alpha_mean = 1.0f;
  c.init_log_alpha_stddev = 10.0f;
  c.epsilon_stddev = 1e-4f;
  c.batch_size = 64;
  c.seed = 7;
  return c;
}

// Mean over states of ||mu(s) - f(s)||, the distance of the policy mean from the optimum.
inline float optimumError(MpoLearner& learner, const Bandit& task, int states, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  double total = 0;
  for (int k = 0; k < states; ++k) {
    const Eigen::VectorXf s = task.state(rng);
    total += (learner.act(s, false) - task.optimum(s)).norm();
  }
  return static_cast<float>(total / states);
}

}  // namespace testing
}  // namespace quadruped_mpo
