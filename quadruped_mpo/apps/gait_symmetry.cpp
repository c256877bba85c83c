// How symmetric the gait of a trained policy is: loads a run's checkpoint (with the config of its
// settings.yaml; runs of train_move, the learner node and train_from_bag alike), or its policy.bin
// (export_policy) where no checkpoint is kept, as in the study runs committed under doc/; runs
// episodes with the mean policy and prints the policy mirror error and the two torque symmetry
// indices (policy_evaluation.h says what they measure).
//   rosrun quadruped_mpo gait_symmetry --run-dir DIR [--episodes N] [--seed S]
// Episode seeds are quadruped_common::episodeSeed(S, i), S = 1000003 by default (not a training
// seed). `evaluate` measures from the fixed evaluation set instead, righting included.
#include <Eigen/Core>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_common/seeds.h"
#include "quadruped_mpo/core/mpo_fields.h"
#include "quadruped_mpo/experiment/policy_evaluation.h"
#include "quadruped_mpo/experiment/run_settings.h"

namespace {

// The policy file export_policy writes into a run directory (the study's harvest names it so).
constexpr const char* kPolicyFile = "policy.bin";

}  // namespace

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
    // The run's checkpoint, or the policy file exported from it when only that is kept.
    const std::string checkpoint = run_dir + "/" + quadruped_mpo::RunFiles::kCheckpoint;
    const std::string policy_file = run_dir + "/" + kPolicyFile;
    const bool from_checkpoint = std::filesystem::exists(checkpoint);
    if (!from_checkpoint && !std::filesystem::exists(policy_file)) {
      throw std::runtime_error("run directory '" + run_dir + "' holds neither " + quadruped_mpo::RunFiles::kCheckpoint +
                               " nor " + kPolicyFile);
    }
    // A policy file's episode length, batch and seed come from the run's settings.yaml when it is kept
    // beside the file (the file holds the task, the condition and the policy itself).
    std::optional<quadruped_mpo::ExperimentConfig> settings;
    if (!from_checkpoint && std::filesystem::exists(run_dir + "/" + quadruped_mpo::RunFiles::kSettings)) {
      settings = quadruped_mpo::readRunSettings(run_dir);
    }
    const quadruped_mpo::LoadedRun run =
        from_checkpoint ? quadruped_mpo::loadRun(checkpoint)
                        : quadruped_mpo::loadRun(policy_file, std::nullopt,
                                                 settings ? std::optional<int>(settings->episode_steps) : std::nullopt);
    std::vector<std::uint64_t> seeds;
    for (int e = 0; e < episodes; ++e) seeds.push_back(quadruped_common::episodeSeed(seed, static_cast<std::uint64_t>(e)));
    const quadruped_mpo::PolicyEvaluation result = quadruped_mpo::evaluatePolicy(run, seeds);
    const quadruped_mpo::ExperimentConfig& config = run.config;
    // The run line: batch and seed from the checkpoint or the settings; a bare policy file has neither.
    const quadruped_mpo::MpoConfig* mpo = from_checkpoint ? &config.agent.mpo : settings ? &settings->agent.mpo : nullptr;
    std::printf("run: %s (%s, %s", run_dir.c_str(), quadruped_sim::toString(config.task),
                quadruped_mpo::toString(config.agent.mpo.condition));
    if (mpo) std::printf(", batch %d, seed %llu", mpo->batch_size, static_cast<unsigned long long>(mpo->seed));
    if (from_checkpoint) std::printf("), %lld gradient steps\n", static_cast<long long>(run.gradient_steps));
    else std::printf("), from %s\n", kPolicyFile);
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
