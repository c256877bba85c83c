// One MPO training run on the Move task in-process at full speed (no ROS):
//   rosrun quadruped_mpo train_move --task walk --condition augmented --batch-size 256 --seed 0 \
//       --env-steps 200000 --output-dir results/walk_augmented_b256_s0 [--resume]
// Writes learning_curve.csv (a row per episode), checkpoint.bin, config.txt and, at the end, done.
// Exit status 0 when the run finished (or was done already), 1 when it failed, 2 for bad arguments.
#include <Eigen/Core>

#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_mpo/experiment.h"

namespace {

const char* kUsage =
    "usage: train_move --output-dir DIR (--env-steps N | --gradient-steps N) [options]\n"
    "  --task walk|run              Move task (walk)\n"
    "  --condition normal|augmented plain MPO or MPO with mirrored data (normal)\n"
    "  --batch-size N               learner batch (256)\n"
    "  --seed S                     learner and episode seeds (0)\n"
    "  --env-steps N                budget of training environment steps (0: none)\n"
    "  --gradient-steps N           budget of gradient steps (0: none)\n"
    "  --eval-interval K            an evaluation episode after every K training episodes (10; 0: none)\n"
    "  --episode-steps N            steps per episode (1000)\n"
    "  --checkpoint-interval E      episodes between checkpoints (20; 0: only at the end)\n"
    "  --resume                     continue from DIR's checkpoint; skip a run marked done\n"
    "  --learner-steps-per-env-step R  gradient steps per env step (0: samples_per_insert / batch_size)\n"
    "  --samples-per-insert X       replay ratio (32)\n"
    "  --min-replay N               transitions before learning starts (1000)\n"
    "  --replay-size N              replay capacity (1000000)\n"
    "  --policy-layers A,B,...      policy hidden sizes (256,256,256)\n"
    "  --critic-layers A,B,...      critic hidden sizes (512,512,256)\n"
    "  --num-samples N              action samples per state (20)\n"
    "  --target-period N            learner steps between target copies (250)\n"
    "  --threads T                  Eigen/OpenMP threads of the learner (1)\n"
    "  --quiet                      no progress lines\n";

[[noreturn]] void badArgument(const std::string& message) {
  std::cerr << "train_move: " << message << "\n" << kUsage;
  std::exit(2);
}

long long parseInteger(const std::string& name, const std::string& text) {
  try {
    std::size_t used = 0;
    const long long value = std::stoll(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  badArgument(name + " takes an integer, not '" + text + "'");
}

double parseNumber(const std::string& name, const std::string& text) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  badArgument(name + " takes a number, not '" + text + "'");
}

std::vector<int> parseLayers(const std::string& name, const std::string& text) {
  std::vector<int> layers;
  std::stringstream parts(text);
  for (std::string part; std::getline(parts, part, ',');) layers.push_back(static_cast<int>(parseInteger(name, part)));
  if (layers.empty()) badArgument(name + " needs at least one layer size");
  return layers;
}

}  // namespace

int main(int argc, char** argv) {
  quadruped_mpo::ExperimentConfig config;
  int threads = 1;
  // Arguments: every option takes one value except --resume, --quiet and --help.
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        std::cout << kUsage;
        return 0;
      }
      if (arg == "--resume") {
        config.resume = true;
        continue;
      }
      if (arg == "--quiet") {
        config.progress = false;
        continue;
      }
      if (i + 1 >= argc) badArgument("'" + arg + "' needs a value or is unknown");
      const std::string value = argv[++i];
      quadruped_mpo::MpoConfig& mpo = config.agent.mpo;
      if (arg == "--task") config.task = quadruped_sim::parseTask(value);
      else if (arg == "--condition") config.condition = quadruped_mpo::parseCondition(value);
      else if (arg == "--batch-size") mpo.batch_size = static_cast<int>(parseInteger(arg, value));
      else if (arg == "--seed") mpo.seed = static_cast<std::uint64_t>(parseInteger(arg, value));
      else if (arg == "--env-steps") config.environment_step_budget = parseInteger(arg, value);
      else if (arg == "--gradient-steps") config.gradient_step_budget = parseInteger(arg, value);
      else if (arg == "--eval-interval") config.agent.evaluation_interval = static_cast<int>(parseInteger(arg, value));
      else if (arg == "--episode-steps") config.episode_steps = static_cast<int>(parseInteger(arg, value));
      else if (arg == "--checkpoint-interval") config.checkpoint_interval = static_cast<int>(parseInteger(arg, value));
      else if (arg == "--output-dir") config.output_dir = value;
      else if (arg == "--learner-steps-per-env-step") config.agent.learner_steps_per_env_step = parseNumber(arg, value);
      else if (arg == "--samples-per-insert") mpo.samples_per_insert = static_cast<float>(parseNumber(arg, value));
      else if (arg == "--min-replay") mpo.min_replay_size = static_cast<int>(parseInteger(arg, value));
      else if (arg == "--replay-size") mpo.replay_size = static_cast<int>(parseInteger(arg, value));
      else if (arg == "--policy-layers") mpo.policy_layers = parseLayers(arg, value);
      else if (arg == "--critic-layers") mpo.critic_layers = parseLayers(arg, value);
      else if (arg == "--num-samples") mpo.num_samples = static_cast<int>(parseInteger(arg, value));
      else if (arg == "--target-period") mpo.target_update_period = static_cast<int>(parseInteger(arg, value));
      else if (arg == "--threads") threads = static_cast<int>(parseInteger(arg, value));
      else badArgument("unknown argument '" + arg + "'");
    }
    if (threads < 1) badArgument("--threads must be >= 1, got " + std::to_string(threads));
    config.validate();
  } catch (const std::invalid_argument& e) {
    badArgument(e.what());
  }

  // Parallel runs of a grid each take one core: the learner's products follow --threads.
  Eigen::setNbThreads(threads);
  try {
    quadruped_mpo::runExperiment(config, std::cout);
  } catch (const std::exception& e) {
    std::cerr << "train_move: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
