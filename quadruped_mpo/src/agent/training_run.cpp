#include "quadruped_mpo/agent/training_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/csv_writer.h"
#include "quadruped_mpo/core/product_precision.h"

namespace quadruped_mpo {

namespace {

bool fileExists(const std::string& path) {
  std::error_code error;
  return std::filesystem::exists(path, error);
}

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// "123.4" or "-" for NaN.
std::string number(double value, int precision = 1) {
  if (std::isnan(value)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << value;
  return out.str();
}

// The integer after "name=" on a line of text; -1 when absent.
std::int64_t keyValue(const std::string& text, const std::string& name) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(name + "=", 0) == 0) return std::strtoll(line.c_str() + name.size() + 1, nullptr, 10);
  }
  return -1;
}

// mkdir -p: throws std::runtime_error naming the directory.
void makeDirectories(const std::string& dir, const char* what) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir)) {
    throw std::runtime_error(std::string("cannot create the ") + what + " directory '" + dir + "': " +
                             (error ? error.message() : "not a directory"));
  }
}

}  // namespace

void TrainingRunConfig::validate() const {
  const auto bad = [](const std::string& field, const std::string& value, const std::string& why) {
    throw std::invalid_argument("TrainingRunConfig." + field + " = " + value + " is invalid: " + why);
  };
  if (output_dir.empty()) bad("output_dir", "''", "is empty");
  if (environment_step_budget < 0) bad("environment_step_budget", std::to_string(environment_step_budget), "must be >= 0");
  if (gradient_step_budget < 0) bad("gradient_step_budget", std::to_string(gradient_step_budget), "must be >= 0");
  if (checkpoint_every_steps < 0) bad("checkpoint_every_steps", std::to_string(checkpoint_every_steps), "must be >= 0");
  if (start == RunStart::kFile && resume_file.empty()) bad("resume_file", "''", "is empty but the run starts from a file");
}

TrainingRun::TrainingRun(TrainingRunConfig config, Agent* agent, LineSink lines)
    : config_(std::move(config)), agent_(agent), lines_(std::move(lines)) {
  config_.validate();
  if (agent_ == nullptr) throw std::invalid_argument("TrainingRun: no agent");
  curve_path_ = config_.curve_path.empty() ? config_.output_dir + "/" + RunFiles::kCurve : config_.curve_path;
  checkpoint_path_ = config_.output_dir + "/" + RunFiles::kCheckpoint;
  done_path_ = config_.output_dir + "/" + RunFiles::kDone;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  summary_.last_episode_return = nan;
  summary_.last_evaluation_return = nan;
}

TrainingRun::~TrainingRun() = default;

void TrainingRun::say(const std::string& line) const {
  if (lines_) lines_(line);
}

std::string TrainingRun::resumeSource(const TrainingRunConfig& config) {
  if (config.start == RunStart::kFile) return config.resume_file;
  const std::string checkpoint = config.output_dir + "/" + RunFiles::kCheckpoint;
  if (config.start == RunStart::kResume && fileExists(checkpoint)) return checkpoint;
  return "";
}

bool TrainingRun::open() {
  // A fresh run does not replace another one unless told to.
  if (config_.start == RunStart::kFresh && !config_.overwrite) {
    std::string found;
    for (const std::string& path : {checkpoint_path_, curve_path_, done_path_}) {
      if (fileExists(path)) found += (found.empty() ? "" : ", ") + std::filesystem::path(path).filename().string();
    }
    if (!found.empty()) {
      throw ExistingRun("'" + config_.output_dir + "' already holds a run (" + found +
                        "): resume it or overwrite it on purpose" +
                        (config_.start_options.empty() ? "" : " (" + config_.start_options + ")") +
                        "; nothing was changed");
    }
  }
  // The directory; a finished run is not run again.
  makeDirectories(config_.output_dir, "output");
  if (config_.start == RunStart::kResume && fileExists(done_path_)) {
    const std::string done = quadruped_common::readWholeFile(done_path_);
    const std::int64_t environment_steps = keyValue(done, "environment_steps");
    const std::int64_t gradient_steps = keyValue(done, "gradient_steps");
    if ((config_.environment_step_budget > 0 && environment_steps >= config_.environment_step_budget) ||
        (config_.gradient_step_budget > 0 && gradient_steps >= config_.gradient_step_budget)) {
      summary_.already_done = true;
      say(config_.output_dir + " is done already (" + RunFiles::kDone + ": " + std::to_string(environment_steps) +
          " env steps, " + std::to_string(gradient_steps) + " gradient steps)");
      return false;
    }
  }

  // The agent from a checkpoint when resuming; a fresh run replaces the directory's files.
  const std::string resume_from = resumeSource(config_);
  if (!resume_from.empty()) {
    agent_->load(resume_from);  // names the file and the problem, and leaves the agent as it was
    truncateCurve(curve_path_, agent_->episodes());
    summary_.resumed = true;
    say("resumed from " + resume_from + " at episode " + std::to_string(agent_->episodes()) + ", " +
        std::to_string(agent_->environmentSteps()) + " env steps, " + std::to_string(agent_->gradientSteps()) +
        " gradient steps, replay " + std::to_string(agent_->replaySize()));
  } else {
    std::remove(checkpoint_path_.c_str());
  }
  std::remove(done_path_.c_str());

  // settings.yaml, the curve (appended after the checkpoint's rows).
  quadruped_common::writeFileAtomically(config_.output_dir + "/" + RunFiles::kSettings, settingsText());
  const auto parent = std::filesystem::path(curve_path_).parent_path();
  if (!parent.empty()) makeDirectories(parent.string(), "learning curve");
  curve_ = std::make_unique<quadruped_common::CsvWriter>(curve_path_, statisticsColumns(), /*append=*/summary_.resumed);

  next_checkpoint_ = nextCheckpointAfter(agent_->environmentSteps());
  startClock();
  open_ = true;
  return true;
}

std::string TrainingRun::settingsText() const {
  // The driver's settings, then the shell's own, the schedule and the process's matrix products
  // (product_precision.h), which every driver has.
  RunSettings run = config_.settings;
  run.insert(run.end(), {{"environment_step_budget", std::to_string(config_.environment_step_budget)},
                         {"gradient_step_budget", std::to_string(config_.gradient_step_budget)},
                         {"checkpoint_every_steps", std::to_string(config_.checkpoint_every_steps)},
                         {"schedule", toString(agent_->config().schedule)},
                         {"matmul_precision", productPrecisionName(productPrecision())}});
  return quadruped_mpo::settingsText(agent_->config(), run);
}

void TrainingRun::startClock() {
  start_gradient_steps_ = agent_->gradientSteps();
  start_steps_ = agent_->environmentSteps() + agent_->evaluationSteps();
  start_seconds_ = nowSeconds();
}

std::string TrainingRun::progressLine(const StatisticsRow& row, double last_episode_return,
                                      double last_evaluation_return) {
  if (row.evaluation && std::isnan(row.evaluation_mean_return)) return {};
  std::ostringstream line;
  line << "episode " << row.episode << (row.evaluation ? " eval " : " train") << "  env_steps "
       << row.environment_steps << "  grad_steps " << row.gradient_step << "  return " << number(last_episode_return)
       << "  eval_return " << number(last_evaluation_return);
  if (row.evaluation) line << "  righting " << number(row.righting_rate, 2) << "  upright_return " << number(row.upright_return);
  line << "  grad_steps/s " << number(row.gradient_steps_per_second) << "  replay " << row.replay_size;
  if (row.skipped_updates > 0) line << "  skipped_updates " << row.skipped_updates;
  if (row.foreign_steps > 0) line << "  foreign_steps " << row.foreign_steps;
  return line.str();
}

void TrainingRun::writeRows() {
  if (!open_) throw std::logic_error("TrainingRun: writeRows() before open()");
  StatisticsRow row;
  while (agent_->popRow(&row)) {
    curve_->writeRow(statisticsValues(row));
    // The evaluation return is the block's mean, carried by its last row.
    if (row.evaluation) {
      if (!std::isnan(row.evaluation_mean_return)) summary_.last_evaluation_return = row.evaluation_mean_return;
    } else {
      summary_.last_episode_return = row.episode_return;
    }
    const std::string line = progressLine(row, summary_.last_episode_return, summary_.last_evaluation_return);
    if (!line.empty()) say(line);
    if (row_hook_) row_hook_(row);
  }
}

bool TrainingRun::checkpointDue() const { return agent_->environmentSteps() >= next_checkpoint_; }

bool TrainingRun::checkpoint(const char* why) {
  next_checkpoint_ = nextCheckpointAfter(agent_->environmentSteps());
  const double start = nowSeconds();
  try {
    agent_->save(checkpoint_path_);
  } catch (const std::exception& e) {
    say(std::string("the ") + why + " checkpoint failed: " + e.what() + "; " + checkpoint_path_ +
        " keeps the previous one (if any)");
    return false;
  }
  std::ostringstream line;
  line << why << " checkpoint at episode " << agent_->episodes() << ", " << agent_->environmentSteps()
       << " env steps, " << agent_->gradientSteps() << " gradient steps -> " << checkpoint_path_ << " ("
       << number(nowSeconds() - start, 2) << " s)";
  say(line.str());
  return true;
}

bool TrainingRun::afterEpisode() {
  writeRows();
  if (finished()) return false;
  if (checkpointDue() && agent_->betweenEpisodes()) checkpoint("periodic");
  return true;
}

bool TrainingRun::budgetReached() const {
  return (config_.environment_step_budget > 0 && agent_->environmentSteps() >= config_.environment_step_budget) ||
         (config_.gradient_step_budget > 0 && agent_->gradientSteps() >= config_.gradient_step_budget);
}

bool TrainingRun::finished() const { return budgetReached() && !agent_->evaluating(); }

RunSummary TrainingRun::finish(const std::string& reason, const std::vector<std::pair<std::string, std::string>>& extra) {
  if (!open_ || finished_) return summary_;
  finished_ = true;
  writeRows();
  // An episode that cannot finish (the sims stop with us, a bag cut short) ends here as an
  // interrupted one; the resumed run starts a new episode, as the environment does.
  if (!agent_->betweenEpisodes()) {
    say("stopped inside an episode at " + std::to_string(agent_->environmentSteps()) +
        " env steps; it ends there as an interrupted episode");
    agent_->interruptEpisode();
  }
  summary_.checkpoint_saved = checkpoint("final");

  // Counters, then the done marker: one set of keys for every driver, the driver's own after them.
  const double wall = nowSeconds() - start_seconds_;
  const std::int64_t steps = agent_->environmentSteps() + agent_->evaluationSteps() - start_steps_;
  summary_.wall_seconds = wall;
  summary_.gradient_steps = agent_->gradientSteps();
  summary_.environment_steps = agent_->environmentSteps();
  summary_.evaluation_steps = agent_->evaluationSteps();
  summary_.episodes = agent_->episodes();
  summary_.environment_steps_per_second = wall > 0 ? static_cast<double>(steps) / wall : 0.0;
  summary_.gradient_steps_per_second =
      wall > 0 ? static_cast<double>(agent_->gradientSteps() - start_gradient_steps_) / wall : 0.0;
  const std::int64_t copies = agent_->learner().augmentation().copies();
  std::ostringstream done;
  done << "reason=" << reason << "\ncheckpoint_saved=" << (summary_.checkpoint_saved ? "true" : "false")
       << "\ngradient_steps=" << summary_.gradient_steps << "\nenvironment_steps=" << summary_.environment_steps
       << "\nevaluation_steps=" << summary_.evaluation_steps << "\nepisodes=" << summary_.episodes
       << "\ninterrupted_episodes=" << agent_->interruptedEpisodes() << "\nforeign_steps=" << agent_->foreignSteps()
       << "\nreplay_size=" << agent_->replaySize()
       << "\nmirrored_transitions=" << (copies - 1) * agent_->replaySize()
       << "\nlast_episode_return=" << summary_.last_episode_return
       << "\nlast_evaluation_return=" << summary_.last_evaluation_return << "\nwall_seconds=" << wall
       << "\nenvironment_steps_per_second=" << summary_.environment_steps_per_second
       << "\ngradient_steps_per_second=" << summary_.gradient_steps_per_second << '\n';
  for (const auto& [key, value] : extra) done << key << '=' << value << '\n';
  quadruped_common::writeFileAtomically(done_path_, done.str());

  std::ostringstream line;
  line << "done (" << reason << "): " << summary_.episodes << " episodes, " << summary_.environment_steps
       << " env steps, " << summary_.gradient_steps << " gradient steps, replay " << agent_->replaySize() << " in "
       << number(wall) << " s (" << number(summary_.environment_steps_per_second) << " env steps/s, "
       << number(summary_.gradient_steps_per_second, 2) << " gradient steps/s) -> " << config_.output_dir;
  say(line.str());
  return summary_;
}

std::int64_t TrainingRun::nextCheckpointAfter(std::int64_t steps) const {
  if (config_.checkpoint_every_steps <= 0) return std::numeric_limits<std::int64_t>::max();
  return (steps / config_.checkpoint_every_steps + 1) * config_.checkpoint_every_steps;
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

}  // namespace quadruped_mpo
