// A trained policy's figures from any run's checkpoint (train_move, the learner node,
// train_from_bag) or a policy file (export_policy), in-process and fast, writing nothing:
//   rosrun quadruped_mpo evaluate --checkpoint DIR/checkpoint.bin [--episodes N (20)]
//       [--task walk|run] [--episode-steps N]
// Episodes of the mean policy from the first N start states of the fixed evaluation set (the
// ones every training run's evaluations use), then: the mean return and each episode's, the
// righting rate (back starts that end upright), the upright starts' mean return, the policy mirror
// error, the two torque symmetry indices and the critic's value of the visited back, side and
// upright states (policy_evaluation.h). The config comes from
// settings.yaml beside the checkpoint; --task and --episode-steps override it (a learner node's
// run does not know its sim's task). Exit status 0, 1 when the run cannot be read, 2 for bad
// arguments.
#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_mpo/core/mpo_fields.h"
#include "quadruped_mpo/experiment/policy_evaluation.h"

namespace {

constexpr const char* kUsage =
    "usage: evaluate --checkpoint FILE [--episodes N (20)] [--task walk|run] [--episode-steps N]\n"
    "  FILE: a run's checkpoint.bin (settings.yaml beside it) or a policy file (export_policy)\n";

std::string number(double value) {
  if (std::isnan(value)) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", value);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  std::string checkpoint;
  int episodes = 20;
  std::optional<quadruped_sim::Task> task;
  std::optional<int> episode_steps;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        std::cout << kUsage;
        return 0;
      }
      if (i + 1 >= argc) throw std::invalid_argument("'" + arg + "' needs a value or is unknown");
      const std::string value = argv[++i];
      if (arg == "--checkpoint") checkpoint = value;
      else if (arg == "--episodes") quadruped_mpo::parseField(arg, value, &episodes);
      else if (arg == "--task") task = quadruped_sim::parseTask(value);
      else if (arg == "--episode-steps") {
        int steps = 0;
        quadruped_mpo::parseField(arg, value, &steps);
        episode_steps = steps;
      } else {
        throw std::invalid_argument("unknown argument '" + arg + "'");
      }
    }
    if (checkpoint.empty()) throw std::invalid_argument("--checkpoint is missing");
    if (episodes < 1) throw std::invalid_argument("--episodes " + std::to_string(episodes) + " must be >= 1");
  } catch (const std::invalid_argument& e) {
    std::cerr << "evaluate: " << e.what() << "\n" << kUsage;
    return 2;
  }

  try {
    Eigen::setNbThreads(1);
    const quadruped_mpo::LoadedRun run = quadruped_mpo::loadRun(checkpoint, task, episode_steps);
    const quadruped_mpo::PolicyEvaluation result =
        quadruped_mpo::evaluatePolicy(run, quadruped_mpo::evaluationSetSeeds(episodes));
    std::printf("checkpoint: %s (%s, %s, %lld env steps, %lld gradient steps)\n", checkpoint.c_str(),
                quadruped_sim::toString(run.config.task), quadruped_mpo::toString(run.config.agent.mpo.condition),
                static_cast<long long>(run.environment_steps), static_cast<long long>(run.gradient_steps));
    std::printf("episodes: %d of the fixed evaluation set x %d steps, returns:", episodes, run.config.episode_steps);
    for (double r : result.returns) std::printf(" %.1f", r);
    std::printf("\nmean_return: %s\nrighting_rate: %s\nupright_return: %s\n", number(result.mean_return).c_str(),
                number(result.righting_rate).c_str(), number(result.upright_return).c_str());
    std::printf("policy_mirror_error: %.6f\n", result.policy_mirror_error);
    std::printf("torque_symmetry_index_instantaneous: %.4f\n", result.torque_symmetry_instantaneous);
    std::printf("torque_symmetry_index_robinson: %.4f\n", result.torque_symmetry_robinson);
    std::printf("critic_value_back: %s (%lld states)\ncritic_value_side: %s (%lld states)\n"
                "critic_value_upright: %s (%lld states)\n",
                number(result.q_back).c_str(), static_cast<long long>(result.states_back), number(result.q_side).c_str(),
                static_cast<long long>(result.states_side), number(result.q_upright).c_str(),
                static_cast<long long>(result.states_upright));
    std::printf("policy_stddev_back: %s\npolicy_stddev_side: %s\npolicy_stddev_upright: %s\n",
                number(result.stddev_back).c_str(), number(result.stddev_side).c_str(),
                number(result.stddev_upright).c_str());
    std::printf("mean_beyond_clip_back: %s\nmean_beyond_clip_side: %s\nmean_beyond_clip_upright: %s\n",
                number(result.beyond_clip_back).c_str(), number(result.beyond_clip_side).c_str(),
                number(result.beyond_clip_upright).c_str());
  } catch (const std::exception& e) {
    std::cerr << "evaluate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
