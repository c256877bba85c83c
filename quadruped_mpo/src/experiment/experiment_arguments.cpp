#include "quadruped_mpo/experiment/experiment_arguments.h"

#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "quadruped_common/atomic_file.h"
#include "quadruped_mpo/agent/agent_fields.h"
#include "quadruped_mpo/agent/config_file.h"
#include "quadruped_mpo/agent/presets.h"

namespace quadruped_mpo {

namespace {

// The options that are not agent fields (agent_fields.h gives the rest of the usage), each line
// ending with its default as ExperimentConfig and ExperimentArguments hold it.
std::string runUsage() {
  const ExperimentConfig run;
  const ExperimentArguments arguments;
  std::ostringstream out;
  out << "usage: train_move --output-dir DIR (--env-steps N | --gradient-steps N) [options]\n"
      << "  --preset NAME                the settings the other options start from: a YAML file of\n"
      << "                               launch_scripts/config (default: the project's; paper: the paper's MPO)\n"
      << "  --config FILE.yaml           settings by name (the fields below), after the preset, before the\n"
      << "                               other options\n"
      << "  --task walk|run              Move task (" << quadruped_sim::toString(run.task) << ")\n"
      << "  --condition C                normal|augmented|mirror_loss|equivariant (" << toString(run.agent.mpo.condition) << ")\n"
      << "                               plain MPO, mirrored data, a mirror penalty on the policy mean\n"
      << "                               (--mirror-loss-weight), or a symmetrised policy and critic\n"
      << "  --env-steps N                budget of training environment steps (0: none)\n"
      << "  --gradient-steps N           budget of gradient steps (0: none)\n"
      << "  --episode-steps N            steps per episode (" << run.episode_steps << ")\n"
      << "  --checkpoint-every N         training env steps between checkpoints, at the next episode end\n"
      << "                               (" << run.checkpoint_every_steps << "; 0: only at the end)\n"
      << "  --resume                     continue from DIR's checkpoint, with the settings it was made with\n"
      << "                               (only its sizes and condition must match); skip a run marked done\n"
      << "  --overwrite                  replace the run DIR holds (without it, or --resume, DIR's run is refused)\n"
      << "  --action-space canonical|raw policy [-1, 1] mapped onto each actuator's range (canonical), or\n"
      << "                               clipped (raw) (" << quadruped_sim::toString(run.action_space) << ")\n"
      << "  --learning-rate X            Adam rate of policy and critic alike (sets both rates below)\n"
      << "  --threads T                  Eigen/OpenMP threads of the learner (" << arguments.threads << ")\n"
      << "  --schedule S                 lockstep|pipelined: gradient steps between a step and its action, or\n"
      << "                               on a worker thread while the next steps run (the acting policy one\n"
      << "                               round of updates behind; deterministic too) ("
      << toString(run.agent.schedule) << ")\n"
      << "  --matmul-precision P         " << productPrecisionChoices("|") << ": the networks' matrix\n"
      << "                               products through Eigen, oneDNN's float32 sgemm, each shape's\n"
      << "                               fastest of OpenBLAS's and oneDNN's, or oneDNN's bfloat16 matmul\n"
      << "                               (" << productPrecisionName(arguments.matmul_precision)
      << "; the oneDNN ones need it, float32_mixed also\n"
      << "                               OpenBLAS, bfloat16 a CPU with avx512_bf16)\n"
      << "  --quiet                      no progress lines\n"
      << "  --help                       this text\n"
      << "the agent's hyper-parameters (agent_fields.h; defaults of the preset default):\n";
  return out.str();
}

std::int64_t parseInteger(const std::string& name, const std::string& text) {
  std::uint64_t magnitude = 0;
  const bool negative = !text.empty() && text[0] == '-';
  parseField(name, negative ? text.substr(1) : text, &magnitude);
  if (magnitude > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    throw std::invalid_argument(name + " = " + text + " is out of range");
  }
  return negative ? -static_cast<std::int64_t>(magnitude) : static_cast<std::int64_t>(magnitude);
}

}  // namespace

std::string experimentUsage() { return runUsage() + fieldUsage(AgentConfig()); }

ExperimentArguments parseExperimentArguments(const std::vector<std::string>& arguments, const ExperimentConfig& start) {
  ExperimentArguments parsed;
  parsed.config = start;
  ExperimentConfig& config = parsed.config;
  // The preset first, then the config files, wherever they stand: the other options change their
  // fields.
  for (std::size_t i = 0; i + 1 < arguments.size(); ++i) {
    if (arguments[i] == "--preset") config.agent = presetConfig(arguments[i + 1]);
  }
  for (std::size_t i = 0; i + 1 < arguments.size(); ++i) {
    if (arguments[i] == "--config") applyConfigFile(arguments[i + 1], &config.agent);
  }
  float samples_per_insert = 0;  // --samples-per-insert, when given
  // Every option takes one value except the flags --resume, --overwrite, --quiet and --help.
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
    if (arg == "--overwrite") {
      config.overwrite = true;
      continue;
    }
    if (arg == "--quiet") {
      config.progress = false;
      continue;
    }
    if (i + 1 >= arguments.size()) throw std::invalid_argument("'" + arg + "' needs a value or is unknown");
    const std::string& value = arguments[++i];
    if (arg == "--preset" || arg == "--config") continue;  // applied above
    if (arg == "--task") config.task = quadruped_sim::parseTask(value);
    else if (arg == "--condition") config.agent.mpo.condition = parseCondition(value);
    else if (arg == "--env-steps") config.environment_step_budget = parseInteger(arg, value);
    else if (arg == "--gradient-steps") config.gradient_step_budget = parseInteger(arg, value);
    else if (arg == "--episode-steps") parseField(arg, value, &config.episode_steps);
    else if (arg == "--checkpoint-every") config.checkpoint_every_steps = parseInteger(arg, value);
    else if (arg == "--checkpoint-interval") {
      throw std::invalid_argument("--checkpoint-interval (episodes) is replaced by --checkpoint-every N (env steps)");
    }
    else if (arg == "--output-dir") config.output_dir = value;
    else if (arg == "--learning-rate") {
      parseField(arg, value, &config.agent.mpo.policy_learning_rate);
      config.agent.mpo.critic_learning_rate = config.agent.mpo.policy_learning_rate;
    }
    else if (arg == "--action-space") config.action_space = quadruped_sim::parseActionSpace(value.c_str());
    else if (arg == "--threads") parseField(arg, value, &parsed.threads);
    else if (arg == "--schedule") {
      try {
        config.agent.schedule = parseLearnerSchedule(value);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("--schedule: " + std::string(e.what()));
      }
      if (config.agent.schedule == LearnerSchedule::kFreeRunning) {
        throw std::invalid_argument("--schedule free needs a learner thread beside a paced sim (train.launch mode:=free); "
                                    "in-process runs are lockstep or pipelined");
      }
    }
    else if (arg == "--samples-per-insert") {
      // The older way to give the update ratio (an arguments.txt of the runs under doc/ holds it):
      // samples_per_insert / batch_size gradient steps per env step, once the batch size is known.
      parseField(arg, value, &samples_per_insert);
      parsed.warnings.push_back("--samples-per-insert is an older way to give the update ratio: "
                                "--learner-steps-per-env-step is samples_per_insert / batch_size");
    }
    else if (arg == "--matmul-precision") {
      try {
        parsed.matmul_precision = parseProductPrecision(value);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("--matmul-precision: " + std::string(e.what()));
      }
    }
    else {
      // An agent field by its flag (agent_fields.h).
      bool known = false;
      forEachAgentField(config.agent, [&](const FieldInfo& info, auto& field) {
        if (!info.option) return;
        const bool alias = info.alias != nullptr && arg == info.alias;
        if (arg != flagOf(info) && !alias) return;
        if (alias) parsed.warnings.push_back(arg + " is an older spelling of " + flagOf(info));
        parseField(arg, value, &field);
        known = true;
      });
      if (!known) throw std::invalid_argument("unknown argument '" + arg + "'");
    }
  }
  if (samples_per_insert > 0) {
    config.agent.learner_steps_per_env_step = samples_per_insert / config.agent.mpo.batch_size;
  }
  if (parsed.threads < 1) throw std::invalid_argument("--threads must be >= 1, got " + std::to_string(parsed.threads));
  config.validate();
  return parsed;
}

std::vector<std::string> readRunArguments(const std::string& run_dir) {
  std::istringstream lines(quadruped_common::readWholeFile(run_dir + "/" + RunFiles::kArguments));
  std::vector<std::string> arguments;
  for (std::string line; std::getline(lines, line);) arguments.push_back(line);
  return arguments;
}

}  // namespace quadruped_mpo
