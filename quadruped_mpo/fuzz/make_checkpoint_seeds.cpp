// Writes the checkpoint fuzz target's seed inputs into a directory (argv[1]): real checkpoints of
// fuzzAgentConfig() (a fresh learner, a trained learner, an agent after a few episodes, its replay
// blob), each behind the target's mode and flag bytes. Built with -DQUADRUPED_FUZZ=ON.
#include <cstdio>
#include <exception>
#include <string>

#include "fuzz_setup.h"
#include "quadruped_common/atomic_file.h"
#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_mpo/core/replay_buffer.h"

namespace fz = quadruped_mpo::fuzz;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIRECTORY\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  try {
    const quadruped_mpo::AgentConfig config = fz::fuzzAgentConfig();
    // An untrained learner's checkpoint, raw (flags 0) and with the repairs on.
    quadruped_mpo::MpoLearner learner(config.mpo);
    learner.save(dir + "/scratch.bin");
    const std::string fresh = quadruped_common::readWholeFile(dir + "/scratch.bin");
    quadruped_common::writeFileAtomically(dir + "/learner_fresh_raw", fz::seed(fz::kLearner, 0, fresh));
    quadruped_common::writeFileAtomically(dir + "/learner_fresh_repaired",
                                          fz::seed(fz::kLearner, fz::kFixCrc | fz::kFixPayloadLength, fresh));

    // An agent after a few short episodes: replay filled past min_size, some updates, an evaluation.
    quadruped_mpo::Agent agent(config);
    for (int episode = 0; episode < 6; ++episode) {
      quadruped_mpo::StepInfo info;
      info.first = true;
      for (int t = 0; t <= 5; ++t) {
        const float observation[4] = {0.1f * t, -0.2f * episode, 0.3f, 0.05f * (t - episode)};
        info.last = info.truncated = (t == 5);
        info.reward = 0.1 * t;
        agent.observe(observation, 4, info);
        info.first = false;
      }
    }
    agent.save(dir + "/scratch.bin");
    const std::string trained_agent = quadruped_common::readWholeFile(dir + "/scratch.bin");
    quadruped_common::writeFileAtomically(dir + "/agent_trained", fz::seed(fz::kAgent, fz::kFixCrc, trained_agent));
    agent.learner().save(dir + "/scratch.bin");
    const std::string trained = quadruped_common::readWholeFile(dir + "/scratch.bin");
    quadruped_common::writeFileAtomically(dir + "/learner_trained",
                                          fz::seed(fz::kLearner, fz::kFixCrc | fz::kFixPayloadLength, trained));

    // The replay of those episodes as a blob.
    quadruped_mpo::ReplayBuffer replay(config.mpo.observation_dim, config.mpo.action_dim, fz::fuzzReplayConfig());
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector4f s(0.1f * i, 0.2f, -0.3f, 1.0f);
      replay.add(s, Eigen::Vector2f(0.5f, -0.5f), 0.01f * i, 0.99f, s * 0.5f);
    }
    quadruped_common::writeFileAtomically(dir + "/replay_blob", fz::seed(fz::kReplay, fz::kFixCrc, replay.serialize()));
    std::remove((dir + "/scratch.bin").c_str());
    std::printf("make_checkpoint_seeds: learner %zu bytes, agent %zu bytes -> %s\n", trained.size(),
                trained_agent.size(), dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_checkpoint_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
