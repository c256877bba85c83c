#include "quadruped_mpo/experiment_arguments.h"

#include <limits>
#include <sstream>
#include <stdexcept>

#include "quadruped_common/atomic_file.h"
#include "quadruped_mpo/presets.h"

namespace quadruped_mpo {

const char* const kExperimentUsage =
    "usage: train_move --output-dir DIR (--env-steps N | --gradient-steps N) [options]\n"
    "  --preset default|paper       the settings the other options start from (default: the\n"
    "                               project's; paper: the paper's MPO, presets.h)\n"
    "  --task walk|run              Move task (walk)\n"
    "  --condition normal|augmented plain MPO or MPO with mirrored data (normal)\n"
    "  --batch-size N               learner batch (256)\n"
    "  --seed S                     learner and episode seeds (0)\n"
    "  --env-steps N                budget of training environment steps (0: none)\n"
    "  --gradient-steps N           budget of gradient steps (0: none)\n"
    "  --eval-interval K            evaluation after every K training episodes (20; 0: none)\n"
    "  --eval-episodes M            evaluation episodes each time, the first M of one fixed set (20)\n"
    "  --episode-steps N            steps per episode (1000)\n"
    "  --checkpoint-interval E      episodes between checkpoints (20; 0: only at the end)\n"
    "  --resume                     continue from DIR's checkpoint; skip a run marked done\n"
    "  --learner-steps-per-env-step R  gradient steps per env step (0: samples_per_insert / batch_size)\n"
    "  --samples-per-insert X       replay ratio (32)\n"
    "  --min-replay N               transitions before learning starts (1000)\n"
    "  --replay-size N              replay capacity (1000000)\n"
    "  --policy-layers A,B,...      policy hidden sizes (64,64)\n"
    "  --critic-layers A,B,...      critic hidden sizes (128,128)\n"
    "  --num-samples N              action samples per state (20)\n"
    "  --target-period N            learner steps between target copies (100)\n"
    "  --learning-rate X            Adam rate of policy and critic (3e-4)\n"
    "  --epsilon-mean X             M-step mean KL bound per action dimension (1e-2)\n"
    "  --divide-epsilon-mean 0|1    compare each dimension's KL with epsilon_mean / action_dim (0)\n"
    "  --init-stddev X              initial policy stddev (0.7)\n"
    "  --n-step N                   n-step return length (5)\n"
    "  --exploration-correlation C  AR(1) correlation of the exploration noise, [0, 1) (0: white)\n"
    "  --action-space canonical|raw policy [-1, 1] mapped onto each actuator's range (canonical), or clipped (raw)\n"
    "  --threads T                  Eigen/OpenMP threads of the learner (1)\n"
    "  --quiet                      no progress lines\n";

namespace {

long long parseInteger(const std::string& name, const std::string& text) {
  try {
    std::size_t used = 0;
    const long long value = std::stoll(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(name + " takes an integer, not '" + text + "'");
}

double parseNumber(const std::string& name, const std::string& text) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(name + " takes a number, not '" + text + "'");
}

int parseInt(const std::string& name, const std::string& text) {
  const long long value = parseInteger(name, text);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    throw std::invalid_argument(name + " = " + text + " is out of range");
  }
  return static_cast<int>(value);
}

bool parseFlag(const std::string& name, const std::string& text) {
  if (text == "1" || text == "true") return true;
  if (text == "0" || text == "false") return false;
  throw std::invalid_argument(name + " takes 0|1 (or false|true), not '" + text + "'");
}

std::vector<int> parseLayers(const std::string& name, const std::string& text) {
  std::vector<int> layers;
  std::stringstream parts(text);
  for (std::string part; std::getline(parts, part, ',');) layers.push_back(parseInt(name, part));
  if (layers.empty()) throw std::invalid_argument(name + " needs at least one layer size");
  return layers;
}

}  // namespace

ExperimentArguments parseExperimentArguments(const std::vector<std::string>& arguments) {
  ExperimentArguments parsed;
  ExperimentConfig& config = parsed.config;
  // The preset first, wherever it stands: the other options change its fields.
  for (std::size_t i = 0; i + 1 < arguments.size(); ++i) {
    if (arguments[i] == "--preset") config.agent = presetConfig(arguments[i + 1]);
  }
  MpoConfig& mpo = config.agent.mpo;
  // Every option takes one value except the flags --resume, --quiet and --help.
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& arg = arguments[i];
    if (arg == "--help" || arg == "-h") {
      parsed.help = true;
      return parsed;
    }
    if (arg == "--resume") {
      config.resume = true;
      continue;
    }
    if (arg == "--quiet") {
      config.progress = false;
      continue;
    }
    if (i + 1 >= arguments.size()) throw std::invalid_argument("'" + arg + "' needs a value or is unknown");
    const std::string& value = arguments[++i];
    if (arg == "--preset") continue;  // applied above
    if (arg == "--task") config.task = quadruped_sim::parseTask(value);
    else if (arg == "--condition") config.condition = parseCondition(value);
    else if (arg == "--batch-size") mpo.batch_size = parseInt(arg, value);
    else if (arg == "--seed") mpo.seed = static_cast<std::uint64_t>(parseInteger(arg, value));
    else if (arg == "--env-steps") config.environment_step_budget = parseInteger(arg, value);
    else if (arg == "--gradient-steps") config.gradient_step_budget = parseInteger(arg, value);
    else if (arg == "--eval-interval") config.agent.evaluation_interval = parseInt(arg, value);
    else if (arg == "--eval-episodes") config.agent.evaluation_episodes = parseInt(arg, value);
    else if (arg == "--episode-steps") config.episode_steps = parseInt(arg, value);
    else if (arg == "--checkpoint-interval") config.checkpoint_interval = parseInt(arg, value);
    else if (arg == "--output-dir") config.output_dir = value;
    else if (arg == "--learner-steps-per-env-step") config.agent.learner_steps_per_env_step = parseNumber(arg, value);
    else if (arg == "--samples-per-insert") mpo.samples_per_insert = static_cast<float>(parseNumber(arg, value));
    else if (arg == "--min-replay") mpo.min_replay_size = parseInt(arg, value);
    else if (arg == "--replay-size") mpo.replay_size = parseInt(arg, value);
    else if (arg == "--policy-layers") mpo.policy_layers = parseLayers(arg, value);
    else if (arg == "--critic-layers") mpo.critic_layers = parseLayers(arg, value);
    else if (arg == "--num-samples") mpo.num_samples = parseInt(arg, value);
    else if (arg == "--target-period") mpo.target_update_period = parseInt(arg, value);
    else if (arg == "--learning-rate") {
      mpo.policy_learning_rate = mpo.critic_learning_rate = static_cast<float>(parseNumber(arg, value));
    } else if (arg == "--epsilon-mean") mpo.epsilon_mean = static_cast<float>(parseNumber(arg, value));
    else if (arg == "--divide-epsilon-mean") mpo.divide_epsilon_mean_by_action_dim = parseFlag(arg, value);
    else if (arg == "--init-stddev") mpo.init_stddev = static_cast<float>(parseNumber(arg, value));
    else if (arg == "--n-step") mpo.n_step = parseInt(arg, value);
    else if (arg == "--exploration-correlation") {
      config.agent.exploration_correlation = static_cast<float>(parseNumber(arg, value));
    }
    else if (arg == "--action-space") config.action_space = quadruped_sim::parseActionSpace(value.c_str());
    else if (arg == "--threads") parsed.threads = parseInt(arg, value);
    else throw std::invalid_argument("unknown argument '" + arg + "'");
  }
  if (parsed.threads < 1) throw std::invalid_argument("--threads must be >= 1, got " + std::to_string(parsed.threads));
  config.agent.mpo.augmentation = config.condition == Condition::kAugmented;
  config.validate();
  return parsed;
}

std::vector<std::string> readRunArguments(const std::string& run_dir) {
  std::istringstream lines(quadruped_common::readWholeFile(run_dir + "/" + ExperimentFiles::kArguments));
  std::vector<std::string> arguments;
  for (std::string line; std::getline(lines, line);) arguments.push_back(line);
  return arguments;
}

}  // namespace quadruped_mpo
