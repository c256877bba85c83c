// The learner's resident memory around its checkpoints: an agent (the default networks, no
// learning: min_replay_size above the steps) is fed random 1000-step episodes, and after each
// block of 20 episodes (20,000 transitions) it saves a checkpoint; each line gives the replay's
// size and the process's VmRSS before and after the save. A replay transition is 680 bytes, so
// between two saves RSS should grow by about 13.6 MB and a save add only its learner's scratch.
// A program, not a test. Usage: bench_checkpoint_memory [checkpoint path = /tmp/bench_checkpoint_memory.bin] [blocks = 4]
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "quadruped_mpo/agent/agent.h"

namespace {

long residentKb() {
  std::ifstream status("/proc/self/status");
  for (std::string key; status >> key;) {
    if (key == "VmRSS:") {
      long kb = 0;
      status >> kb;
      return kb;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "/tmp/bench_checkpoint_memory.bin";
  const int blocks = argc > 2 ? std::atoi(argv[2]) : 4;
  quadruped_mpo::AgentConfig config;
  config.mpo.replay_size = 1000000;
  config.mpo.min_replay_size = config.mpo.replay_size;  // acting and storing only
  config.evaluation_interval = 0;
  quadruped_mpo::Agent agent(config);
  std::mt19937 rng(1);
  std::normal_distribution<float> normal;
  std::vector<float> observation(config.mpo.observation_dim);
  std::printf("start: VmRSS %.1f MB\n", residentKb() / 1024.0);
  for (int block = 1; block <= blocks; ++block) {
    for (int episode = 0; episode < 20; ++episode) {
      for (int t = 0; t <= 1000; ++t) {
        for (float& x : observation) x = normal(rng);
        quadruped_mpo::StepInfo info;
        info.first = t == 0;
        info.last = info.truncated = t == 1000;
        info.reward = 0.5;
        agent.observe(observation.data(), static_cast<int>(observation.size()), info);
      }
    }
    const long before = residentKb();
    agent.save(path);
    const long after = residentKb();
    std::printf("replay %ld: VmRSS %.1f MB before the save, %.1f MB after (%+.1f MB)\n",
                static_cast<long>(agent.replaySize()), before / 1024.0, after / 1024.0, (after - before) / 1024.0);
  }
  std::remove(path.c_str());
  return 0;
}
