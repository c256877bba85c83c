// The agent's toy world for tests: a tiny config, a mirror of the toy observation and action, and
// a deterministic environment whose episodes the tests run whole.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

#include "quadruped_mpo/agent/agent.h"

namespace quadruped_mpo {
namespace testing {

constexpr int kObs = 4;
constexpr int kAct = 2;

inline AgentConfig tinyConfig() {
  AgentConfig c;
  c.mpo.observation_dim = kObs;
  c.mpo.action_dim = kAct;
  c.mpo.policy_layers = {8};
  c.mpo.critic_layers = {8};
  c.mpo.num_samples = 4;
  c.mpo.batch_size = 16;
  c.mpo.min_replay_size = 20;
  c.mpo.replay_size = 1000;
  c.mpo.target_update_period = 10;
  c.mpo.seed = 7;
  c.learner_steps_per_env_step = 0.25;
  c.evaluation_interval = 2;
  c.evaluation_episodes = 1;
  c.upright_index = 3;  // ToyEnv's last entry (0.05 * episode id) stands in for torso_upright
  return c;
}

// A mirror of the toy observation (swap the first two entries, flip the third) and action (flip
// the first), an involution as the sagittal mirror is.
inline MpoMirror toyMirror() {
  return MpoMirror{quadruped_symmetry::SignedPermutation({1, 0, 2, 3}, {1, 1, -1, 1}),
                   quadruped_symmetry::SignedPermutation({0, 1}, {-1, 1})};
}

// A deterministic toy environment: the state follows the clipped action, the reward prefers
// actions near a target that moves with time. Episodes of `length` steps, truncated at the end.
class ToyEnv {
 public:
  explicit ToyEnv(int length) : length_(length) {}

  std::vector<double> reset(int episode) {
    t_ = 0;
    state_ = {0.1 * episode, -0.2, 0.3, 0.05 * episode};
    return state_;
  }
  // Steps with action; fills reward and the flags.
  std::vector<double> step(const Eigen::VectorXf& action, StepInfo* info) {
    ++t_;
    const double a0 = std::max(-1.0, std::min(1.0, static_cast<double>(action(0))));
    const double a1 = std::max(-1.0, std::min(1.0, static_cast<double>(action(1))));
    state_ = {0.9 * state_[0] + 0.1 * a0, 0.9 * state_[1] + 0.1 * a1, std::sin(0.3 * t_), state_[3]};
    info->reward = -(a0 - 0.5 * state_[2]) * (a0 - 0.5 * state_[2]) - a1 * a1;
    info->discount = 1.0;
    info->first = false;
    info->last = t_ == length_;
    info->truncated = info->last;
    return state_;
  }

 private:
  int length_;
  int t_ = 0;
  std::vector<double> state_;
};

inline StepInfo firstStep() {
  StepInfo info;
  info.first = true;
  return info;
}

// Runs whole episodes; calls `after_step` after every observe() with the returned action.
template <typename F>
void runEpisodes(Agent& agent, ToyEnv& env, int episodes, F after_step) {
  for (int e = 0; e < episodes; ++e) {
    const int id = static_cast<int>(agent.episodes());
    std::vector<double> obs = env.reset(id);
    StepInfo info = firstStep();
    Eigen::VectorXf action = agent.observe(obs.data(), kObs, info);
    after_step(info, action);
    while (!info.last) {
      obs = env.step(action, &info);
      action = agent.observe(obs.data(), kObs, info);
      after_step(info, action);
    }
  }
}

inline void runEpisodes(Agent& agent, ToyEnv& env, int episodes) {
  runEpisodes(agent, env, episodes, [](const StepInfo&, const Eigen::VectorXf&) {});
}

}  // namespace testing
}  // namespace quadruped_mpo
