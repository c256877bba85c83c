// The run around an Agent, one implementation for every driver (train_move in-process, the ROS
// learner node, train_from_bag): the run directory and its files, fresh or resumed, the budgets and
// the checkpoint cadence (both in environment steps), the curve rows and the progress line, and
// the done marker. ROS-free and MuJoCo-free: a driver only moves steps between its environment (a
// MoveEnv, the sims' topics, a bag) and the agent, and calls afterEpisode() at each episode end.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/agent/settings_file.h"
#include "quadruped_mpo/agent/training_statistics.h"

namespace quadruped_common {
class CsvWriter;
}

namespace quadruped_mpo {

// The files of a run, relative to its output directory.
struct RunFiles {
  static constexpr const char* kCurve = "learning_curve.csv";
  static constexpr const char* kCheckpoint = "checkpoint.bin";
  static constexpr const char* kSettings = "settings.yaml";  // settings_file.h
  static constexpr const char* kDone = "done";
  // A directory without settings.yaml (the runs kept under quadruped_mpo/doc/) holds its settings
  // as this train_move command line, one argument per line, and config.txt ("key=value" lines):
  // the readers fall back to them.
  static constexpr const char* kArguments = "arguments.txt";
};

// How a run starts.
enum class RunStart {
  kFresh,   // a new run: a directory that already holds one (its checkpoint, curve or done marker)
            // is refused unless TrainingRunConfig::overwrite says to replace it
  kResume,  // from the directory's checkpoint when there is one (else afresh); a run whose done
            // marker shows the budgets met is not run again (a larger budget continues it)
  kFile,    // from the checkpoint file resume_file (the curve continues in the directory)
};

struct TrainingRunConfig {
  std::string output_dir;  // created if missing
  std::string curve_path;  // "": <output_dir>/learning_curve.csv
  RunStart start = RunStart::kFresh;
  std::string resume_file;  // kFile only
  bool overwrite = false;   // kFresh: replace a run already in output_dir instead of refusing it
  // How the driver's user resumes or overwrites (train_move: "--resume ... --overwrite ..."), for
  // the refusal of an existing run.
  std::string start_options;

  // The run ends at the first episode end at which either budget is met (0: no budget of that
  // kind), once the evaluation block then running is complete. No budget at all: it runs until
  // the driver finishes it (a ROS node until shutdown).
  std::int64_t environment_step_budget = 0;
  std::int64_t gradient_step_budget = 0;
  // A checkpoint at the first episode end at or past every multiple of this many training
  // environment steps (0: only at the end).
  std::int64_t checkpoint_every_steps = 20000;

  // The driver's own settings: settings.yaml's run: mapping lists them, then the budgets, the
  // checkpoint cadence and the agent's schedule.
  RunSettings settings;

  // Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;
};

// What a driver sees of a run: counters of this invocation and the last returns.
struct RunSummary {
  bool already_done = false;  // a resumed run found its done marker: nothing was run
  bool resumed = false;
  bool checkpoint_saved = false;
  std::int64_t gradient_steps = 0;
  std::int64_t environment_steps = 0;
  std::int64_t evaluation_steps = 0;
  std::int64_t episodes = 0;
  double last_episode_return = 0;     // NaN when none
  double last_evaluation_return = 0;  // the last complete evaluation block's mean return; NaN when none
  double wall_seconds = 0;            // of this invocation
  double environment_steps_per_second = 0;  // training and evaluation steps over wall_seconds
  double gradient_steps_per_second = 0;     // this invocation's updates over wall_seconds
};

class TrainingRun {
 public:
  // A line for the user (the progress line, checkpoints, the end); the driver adds its prefix.
  using LineSink = std::function<void(const std::string&)>;
  // Every statistics row as it is written (the learner node publishes it).
  using RowHook = std::function<void(const StatisticsRow&)>;

  // Validates config; nothing is written until open(). lines may be empty (quiet).
  TrainingRun(TrainingRunConfig config, Agent* agent, LineSink lines = {});
  ~TrainingRun();

  // Opens the run: the directory, a done run skipped (false: nothing to run), the agent loaded
  // from the checkpoint when resuming (the curve's rows after it dropped), settings.yaml and the
  // curve. Throws std::runtime_error naming the file when one cannot be
  // read or written (the agent is then as it was), and ExistingRun, changing nothing, for a fresh
  // run into a directory that holds one without overwrite.
  bool open();
  // The checkpoint open() would load for config ("" for a fresh start): the driver builds its agent
  // from checkpointConfig() of it (checkpoint_config.h), so that the run resumes with its settings.
  static std::string resumeSource(const TrainingRunConfig& config);
  void setRowHook(RowHook hook) { row_hook_ = std::move(hook); }
  // The rates of the done marker count from here (open() starts the clock; a driver that then
  // waits for its graph restarts it when the steps begin).
  void startClock();

  // At an episode end: the agent's rows to the curve, the progress line and the hook, then a
  // checkpoint when one is due and the agent is between episodes. Returns false once the run is
  // over (finished()).
  bool afterEpisode();
  // The parts of afterEpisode() for a driver with several actors (the node): rows only, and
  // whether a periodic checkpoint is due.
  void writeRows();
  bool checkpointDue() const;
  // Saves the checkpoint now (between episodes); a failure is reported on the sink and leaves
  // the previous checkpoint (atomic writes): a full disk must not end hours of training. The
  // next one is due a period later. Returns whether it was saved.
  bool checkpoint(const char* why);

  // A budget is met (no budget: never).
  bool budgetReached() const;
  // A budget is met and no evaluation block is running: the driver stops here.
  bool finished() const;

  // The end: an episode still running is interrupted (its steps kept as truncated transitions),
  // the final checkpoint, the done marker (written last: everything else is there), one line.
  // extra: the driver's own counters, appended to the marker as "key=value" lines.
  RunSummary finish(const std::string& reason, const std::vector<std::pair<std::string, std::string>>& extra = {});

  const TrainingRunConfig& config() const { return config_; }
  // What settings.yaml holds: the agent's settings, the driver's under run:.
  std::string settingsText() const;
  const RunSummary& summary() const { return summary_; }
  const std::string& checkpointPath() const { return checkpoint_path_; }
  const std::string& curvePath() const { return curve_path_; }
  bool resumed() const { return summary_.resumed; }
  double lastEpisodeReturn() const { return summary_.last_episode_return; }
  double lastEvaluationReturn() const { return summary_.last_evaluation_return; }

  // The progress line of a row (one format for every driver); empty for an evaluation row
  // inside its block (the block's last row carries its mean).
  static std::string progressLine(const StatisticsRow& row, double last_episode_return, double last_evaluation_return);

 private:
  void say(const std::string& line) const;
  std::int64_t nextCheckpointAfter(std::int64_t steps) const;

  TrainingRunConfig config_;
  Agent* agent_;
  LineSink lines_;
  RowHook row_hook_;
  std::string curve_path_, checkpoint_path_, done_path_;
  std::unique_ptr<quadruped_common::CsvWriter> curve_;
  RunSummary summary_;
  std::int64_t next_checkpoint_ = 0;
  std::int64_t start_gradient_steps_ = 0;
  std::int64_t start_steps_ = 0;
  double start_seconds_ = 0;
  bool open_ = false;
  bool finished_ = false;
};

// A fresh run refused: its directory holds a run already (what() names it, its files and the
// driver's start_options).
class ExistingRun : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Keeps the header and the rows of path whose "episode" column is at most episodes (rewritten
// atomically): a resumed run drops the rows written after its checkpoint. No-op without the file.
// Throws std::runtime_error naming the file when it has no episode column.
void truncateCurve(const std::string& path, std::int64_t episodes);

}  // namespace quadruped_mpo
