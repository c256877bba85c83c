// What quadruped_mpo's fuzz targets and the seed writer share: one tiny agent configuration (the
// seeds must match it to get past the config check) and the input format.
//
// Checkpoint input (fuzz_checkpoint): byte 0 picks the reader (mode % 3: 0 MpoLearner::load, 1 Agent::load, 2
// ReplayBuffer::deserialize), byte 1 holds flags (bit 0: rewrite the trailing CRC-32 so that
// mutations reach the parsers behind it; bit 1, learner files: rewrite the header's payload
// length too), the rest is the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "quadruped_mpo/agent/agent_config.h"
#include "quadruped_mpo/core/replay_buffer.h"

namespace quadruped_mpo {
namespace fuzz {

enum Mode : std::uint8_t { kLearner = 0, kAgent = 1, kReplay = 2, kModes = 3 };
enum Flags : std::uint8_t { kFixCrc = 1, kFixPayloadLength = 2 };

// Small enough that a whole agent checkpoint is a few kB (the corpus stays small).
inline AgentConfig fuzzAgentConfig() {
  AgentConfig c;
  // The fields whose project defaults changed since the corpus was written, pinned (they are in the
  // checkpoints' config fingerprints, which the corpus' files must match to be read past them).
  c.mpo.epsilon_mean = 2.5e-3f;
  c.mpo.divide_epsilon_mean_by_action_dim = true;
  c.mpo.policy_learning_rate = c.mpo.critic_learning_rate = 1e-4f;
  c.mpo.samples_per_insert = 32.0f;
  c.mpo.observation_dim = 4;
  c.mpo.action_dim = 2;
  c.mpo.policy_layers = {8};
  c.mpo.critic_layers = {8};
  c.mpo.num_samples = 4;
  c.mpo.batch_size = 4;
  c.mpo.n_step = 2;
  c.mpo.min_replay_size = 8;
  c.mpo.replay_size = 64;
  c.mpo.target_update_period = 5;
  c.mpo.seed = 3;
  c.learner_steps_per_env_step = 0.5;
  c.evaluation_interval = 2;
  c.evaluation_episodes = 1;
  c.upright_index = 3;  // the toy observation's last entry stands in for torso_upright
  return c;
}

// The replay an agent of fuzzAgentConfig() holds (what Agent::load deserializes into).
inline ReplayBufferConfig fuzzReplayConfig() {
  const AgentConfig c = fuzzAgentConfig();
  ReplayBufferConfig r;
  r.capacity = c.mpo.replay_size;
  r.min_size = c.mpo.min_replay_size;
  r.chunk_size = 16;
  return r;
}

// A seed: the mode and flag bytes, then the file.
inline std::string seed(Mode mode, std::uint8_t flags, const std::string& file) {
  return std::string(1, static_cast<char>(mode)) + std::string(1, static_cast<char>(flags)) + file;
}

}  // namespace fuzz
}  // namespace quadruped_mpo
