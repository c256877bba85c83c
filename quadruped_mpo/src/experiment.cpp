#include "quadruped_mpo/experiment.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/csv_writer.h"
#include "quadruped_symmetry/move_mirror.h"

namespace quadruped_mpo {

namespace {

bool fileExists(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0;
}

// mkdir -p: throws std::runtime_error naming the directory.
void makeDirectories(const std::string& dir) {
  std::string prefix;
  std::stringstream parts(dir);
  if (!dir.empty() && dir[0] == '/') prefix = "/";
  for (std::string part; std::getline(parts, part, '/');) {
    if (part.empty()) continue;
    prefix += part + "/";
    if (::mkdir(prefix.c_str(), 0755) != 0 && errno != EEXIST) {
      throw std::runtime_error("cannot create directory '" + prefix + "' (for output_dir '" + dir + "')");
    }
  }
}

std::string joinPath(const std::string& dir, const char* name) { return dir + "/" + name; }

// "123.4" or "-" for NaN.
std::string number(double value, int precision = 1) {
  if (std::isnan(value)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << value;
  return out.str();
}

bool budgetReached(const ExperimentConfig& config, const Agent& agent) {
  return (config.environment_step_budget > 0 && agent.environmentSteps() >= config.environment_step_budget) ||
         (config.gradient_step_budget > 0 && agent.gradientSteps() >= config.gradient_step_budget);
}

// The integer after "name=" on a line of text; -1 when absent.
std::int64_t keyValue(const std::string& text, const std::string& name) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(name + "=", 0) == 0) return std::strtoll(line.c_str() + name.size() + 1, nullptr, 10);
  }
  return -1;
}

// Whether the run recorded in a done marker already met this config's budgets (a larger budget
// continues a finished run from its checkpoint).
bool doneWithin(const ExperimentConfig& config, const std::string& done_path) {
  const std::string done = quadruped_common::readWholeFile(done_path);
  const std::int64_t environment_steps = keyValue(done, "environment_steps");
  const std::int64_t gradient_steps = keyValue(done, "gradient_steps");
  return (config.environment_step_budget > 0 && environment_steps >= config.environment_step_budget) ||
         (config.gradient_step_budget > 0 && gradient_steps >= config.gradient_step_budget);
}

}  // namespace

Condition parseCondition(const std::string& name) {
  if (name == "normal") return Condition::kNormal;
  if (name == "augmented") return Condition::kAugmented;
  throw std::invalid_argument("condition '" + name + "' is unknown: expected normal or augmented");
}

const char* toString(Condition condition) { return condition == Condition::kAugmented ? "augmented" : "normal"; }

void ExperimentConfig::validate() const {
  AgentConfig agent_config = agent;
  agent_config.mpo.augmentation = condition == Condition::kAugmented;
  agent_config.validate();
  quadruped_sim::MoveEnvConfig env;
  env.episode_steps = episode_steps;
  env.validate();
  if (environment_step_budget < 0 || gradient_step_budget < 0 ||
      (environment_step_budget == 0 && gradient_step_budget == 0)) {
    throw std::invalid_argument("ExperimentConfig: the budgets (environment_step_budget = " +
                                std::to_string(environment_step_budget) + ", gradient_step_budget = " +
                                std::to_string(gradient_step_budget) + ") must be >= 0 and one of them > 0");
  }
  if (output_dir.empty()) throw std::invalid_argument("ExperimentConfig.output_dir is empty");
  if (checkpoint_interval < 0) {
    throw std::invalid_argument("ExperimentConfig.checkpoint_interval = " + std::to_string(checkpoint_interval) +
                                " is invalid: must be >= 0");
  }
}

StepInfo toStepInfo(const quadruped_sim::TimeStep& step) {
  StepInfo info;
  info.reward = step.reward;
  info.discount = step.discount;
  info.first = step.first;
  info.last = step.last;
  info.truncated = step.truncated;
  return info;
}

MpoMirror moveMirror(const quadruped_sim::MoveEnv& env) {
  const quadruped_symmetry::SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror(env);
  return MpoMirror{mirror.observation, mirror.action};
}

void truncateCurve(const std::string& path, std::int64_t episodes) {
  if (!fileExists(path)) return;
  std::istringstream in(quadruped_common::readWholeFile(path));
  std::string header;
  std::getline(in, header);
  // The column that holds the episode count.
  int column = -1, index = 0;
  std::stringstream names(header);
  for (std::string name; std::getline(names, name, ','); ++index) {
    if (name == "episode") column = index;
  }
  if (column < 0) throw std::runtime_error("learning curve '" + path + "' has no episode column: '" + header + "'");
  std::string kept = header + "\n";
  for (std::string line; std::getline(in, line);) {
    // A row cut short by a crash (fewer fields than the header) goes; the others by their episode.
    if (std::count(line.begin(), line.end(), ',') != index - 1) continue;
    std::stringstream fields(line);
    std::string field;
    for (int i = 0; i <= column; ++i) std::getline(fields, field, ',');
    char* end = nullptr;
    const double episode = std::strtod(field.c_str(), &end);
    if (end != field.c_str() && episode <= static_cast<double>(episodes)) kept += line + "\n";
  }
  quadruped_common::writeFileAtomically(path, kept);
}

ExperimentResult runExperiment(const ExperimentConfig& config_in, std::ostream& progress) {
  config_in.validate();
  ExperimentConfig config = config_in;
  config.agent.mpo.augmentation = config.condition == Condition::kAugmented;
  ExperimentResult result;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.last_episode_return = nan;
  result.last_evaluation_return = nan;

  // The output directory; a finished run is not run again.
  makeDirectories(config.output_dir);
  const std::string curve_path = joinPath(config.output_dir, ExperimentFiles::kCurve);
  const std::string checkpoint_path = joinPath(config.output_dir, ExperimentFiles::kCheckpoint);
  const std::string done_path = joinPath(config.output_dir, ExperimentFiles::kDone);
  if (config.resume && fileExists(done_path) && doneWithin(config, done_path)) {
    result.already_done = true;
    if (config.progress) progress << "train_move: " << config.output_dir << " is done already\n";
    return result;
  }
  std::remove(done_path.c_str());

  // Environment, mirror, agent; the agent from the checkpoint when resuming.
  quadruped_sim::MoveEnvConfig env_config;
  env_config.task = config.task;
  env_config.episode_steps = config.episode_steps;
  env_config.action_space = config.action_space;
  quadruped_sim::MoveEnv env(env_config);
  Agent agent(config.agent, moveMirror(env));
  const bool resume = config.resume && fileExists(checkpoint_path);
  if (resume) {
    agent.load(checkpoint_path);
    truncateCurve(curve_path, agent.episodes());
    result.resumed = true;
  } else {
    std::remove(checkpoint_path.c_str());
  }
  std::ostringstream description;
  description << "task=" << quadruped_sim::toString(config.task) << "\ncondition=" << toString(config.condition)
              << "\nepisode_steps=" << config.episode_steps
              << "\naction_space=" << quadruped_sim::toString(config.action_space)
              << "\nenvironment_step_budget=" << config.environment_step_budget
              << "\ngradient_step_budget=" << config.gradient_step_budget << '\n'
              << describe(agent.config());
  quadruped_common::writeFileAtomically(joinPath(config.output_dir, ExperimentFiles::kConfig), description.str());
  if (!config.arguments.empty()) {
    std::string arguments;
    for (const std::string& argument : config.arguments) arguments += argument + "\n";
    quadruped_common::writeFileAtomically(joinPath(config.output_dir, ExperimentFiles::kArguments), arguments);
  }
  quadruped_common::CsvWriter curve(curve_path, statisticsColumns(), /*append=*/resume);
  if (config.progress) {
    progress << "train_move: " << quadruped_sim::toString(config.task) << ", " << toString(config.condition)
             << ", batch " << config.agent.mpo.batch_size << ", seed " << config.agent.mpo.seed << ", "
             << config.agent.learnerStepsPerEnvironmentStep() << " gradient steps per env step -> "
             << config.output_dir << (resume ? " (resumed at episode " + std::to_string(agent.episodes()) + ")" : "")
             << '\n';
  }

  // Episodes until a budget is reached (and the evaluation then due has run).
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t start_gradient_steps = agent.gradientSteps();
  std::int64_t steps_run = 0;
  quadruped_sim::TimeStep step;
  std::vector<double> action(quadruped_sim::MoveEnv::kActionSize);
  while (!budgetReached(config, agent) || agent.evaluating()) {
    // The episode's seed as the agent gives it (and the ROS learner node asks the sim for).
    step = env.reset(agent.nextEpisodeSeed());
    const Eigen::VectorXf* next = &agent.observe(step.observation.data(), static_cast<int>(step.observation.size()),
                                                 toStepInfo(step));
    while (!step.last) {
      for (int i = 0; i < quadruped_sim::MoveEnv::kActionSize; ++i) action[i] = (*next)(i);
      env.step(&step, action.data(), quadruped_sim::MoveEnv::kActionSize);
      next = &agent.observe(step.observation.data(), static_cast<int>(step.observation.size()), toStepInfo(step));
      ++steps_run;
    }

    // The episode's row: CSV, progress line.
    StatisticsRow row;
    while (agent.popRow(&row)) {
      curve.writeRow(statisticsValues(row));
      if (row.evaluation) {
        // The block's mean once it is complete (one row per block carries it).
        if (!std::isnan(row.evaluation_mean_return)) result.last_evaluation_return = row.evaluation_mean_return;
      } else {
        result.last_episode_return = row.episode_return;
      }
      if (!config.progress || (row.evaluation && std::isnan(row.evaluation_mean_return))) continue;
      progress << "episode " << row.episode << (row.evaluation ? " eval " : " train") << "  env_steps "
               << row.environment_steps << "  grad_steps " << row.gradient_step << "  return "
               << number(result.last_episode_return) << "  eval_return " << number(result.last_evaluation_return)
               << (row.evaluation ? "  righting " + number(row.righting_rate, 2) + "  upright_return " +
                                        number(row.upright_return)
                                  : std::string())
               << "  grad_steps/s " << number(row.gradient_steps_per_second) << "  replay " << row.replay_size
               << '\n'
               << std::flush;
    }
    if (config.checkpoint_interval > 0 && agent.episodes() % config.checkpoint_interval == 0) {
      agent.save(checkpoint_path);
    }
  }

  // The end: checkpoint, then the done marker (written last: it means everything else is there).
  agent.save(checkpoint_path);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.gradient_steps = agent.gradientSteps();
  result.environment_steps = agent.environmentSteps();
  result.episodes = agent.episodes();
  if (result.wall_seconds > 0) {
    result.environment_steps_per_second = static_cast<double>(steps_run) / result.wall_seconds;
    result.gradient_steps_per_second =
        static_cast<double>(result.gradient_steps - start_gradient_steps) / result.wall_seconds;
  }
  std::ostringstream done;
  done << "gradient_steps=" << result.gradient_steps << "\nenvironment_steps=" << result.environment_steps
       << "\nepisodes=" << result.episodes << "\nlast_episode_return=" << result.last_episode_return
       << "\nlast_evaluation_return=" << result.last_evaluation_return << '\n';
  quadruped_common::writeFileAtomically(done_path, done.str());
  if (config.progress) {
    progress << "train_move: done, " << result.episodes << " episodes, " << result.environment_steps
             << " env steps, " << result.gradient_steps << " gradient steps in " << number(result.wall_seconds)
             << " s (" << number(result.environment_steps_per_second) << " env steps/s, "
             << number(result.gradient_steps_per_second, 2) << " gradient steps/s)\n";
  }
  return result;
}

}  // namespace quadruped_mpo
