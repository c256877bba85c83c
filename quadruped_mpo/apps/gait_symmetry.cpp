// How symmetric the gait of a trained policy is: loads a run's checkpoint (with the config of its
// settings.yaml; runs of train_move, the learner node and train_from_bag alike), runs
// episodes with the mean policy and prints the policy mirror error and the two torque symmetry
// indices (policy_evaluation.h says what they measure).
//   rosrun quadruped_mpo gait_symmetry --run-dir DIR [--episodes N] [--seed S]
// Episode seeds are quadruped_common::episodeSeed(S, i), S = 1000003 by default (not a training
// seed). `evaluate` measures from the fixed evaluation set instead, righting included.
#include <Eigen/Core>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_common/seeds.h"
#include "quadruped_mpo/core/mpo_fields.h"
#include "quadruped_mpo/experiment/policy_evaluation.h"

int main(int argc, char** argv) {
  std::string run_dir;
  int episodes = 3;
  std::uint64_t seed = 1000003;
  // Arguments: --run-dir DIR, --episodes N, --seed S.
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << "usage: gait_symmetry --run-dir DIR [--episodes N (3)] [--seed S (1000003)]\n";
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "gait_symmetry: '" << arg << "' needs a value or is unknown\n";
      return 2;
    }
    const std::string value = argv[++i];
    // Numbers are parsed whole (a value like "10x" or "ten" is refused, naming the flag).
    try {
      if (arg == "--run-dir") run_dir = value;
      else if (arg == "--episodes") quadruped_mpo::parseField(arg, value, &episodes);
      else if (arg == "--seed") quadruped_mpo::parseField(arg, value, &seed);
      else {
        std::cerr << "gait_symmetry: unknown argument '" << arg << "'\n";
        return 2;
      }
    } catch (const std::exception& e) {
      std::cerr << "gait_symmetry: " << e.what() << "\n";
      return 2;
    }
  }
  if (run_dir.empty() || episodes < 1) {
    std::cerr << "gait_symmetry: needs --run-dir DIR and --episodes >= 1\n";
    return 2;
  }

  try {
    Eigen::setNbThreads(1);
    const quadruped_mpo::LoadedRun run = quadruped_mpo::loadRun(run_dir + "/" + quadruped_mpo::RunFiles::kCheckpoint);
    std::vector<std::uint64_t> seeds;
    for (int e = 0; e < episodes; ++e) seeds.push_back(quadruped_common::episodeSeed(seed, static_cast<std::uint64_t>(e)));
    const quadruped_mpo::PolicyEvaluation result = quadruped_mpo::evaluatePolicy(run, seeds);
    const quadruped_mpo::ExperimentConfig& config = run.config;
    std::printf("run: %s (%s, %s, batch %d, seed %llu), %lld gradient steps\n", run_dir.c_str(),
                quadruped_sim::toString(config.task), quadruped_mpo::toString(config.agent.mpo.condition),
                config.agent.mpo.batch_size, static_cast<unsigned long long>(config.agent.mpo.seed),
                static_cast<long long>(run.gradient_steps));
    std::printf("episodes: %d x %d steps, returns:", episodes, config.episode_steps);
    for (double r : result.returns) std::printf(" %.1f", r);
    std::printf("\npolicy_mirror_error: %.6f\n", result.policy_mirror_error);
    std::printf("torque_symmetry_index_instantaneous: %.4f\n", result.torque_symmetry_instantaneous);
    std::printf("torque_symmetry_index_robinson: %.4f\n", result.torque_symmetry_robinson);
    std::printf("pairs: %zu (", result.pairs.size());
    for (size_t p = 0; p < result.pairs.size(); ++p) std::printf("%s%s", p ? ", " : "", result.pairs[p].c_str());
    std::printf(")\n");
  } catch (const std::exception& e) {
    std::cerr << "gait_symmetry: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
