// One training run in-process at full speed: the Move environment (quadruped_sim) driven by the
// Agent, writing a learning-curve CSV, periodic checkpoints and a "done" marker into an output
// directory, and resuming from its checkpoint. The study's grid runs many of these (run_study.py).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "quadruped_mpo/agent.h"
#include "quadruped_mpo/mirror_augmentation.h"
#include "quadruped_sim/move_env.h"

namespace quadruped_mpo {

// The paper's two conditions: plain MPO, and MPO learning from mirrored data as well.
enum class Condition { kNormal, kAugmented };

// Parses "normal" or "augmented"; throws std::invalid_argument naming the bad value.
Condition parseCondition(const std::string& name);
const char* toString(Condition condition);

struct ExperimentConfig {
  quadruped_sim::Task task = quadruped_sim::Task::kWalk;
  Condition condition = Condition::kNormal;  // sets agent.mpo.augmentation
  int episode_steps = 1000;                  // 1000 is the control suite's 20 s episode
  // How the policy's actions reach the actuators (quadruped_sim/action_mapping.h).
  quadruped_sim::ActionSpace action_space = quadruped_sim::MoveEnvConfig().action_space;
  // Batch size, seed (learner and episode seeds alike), networks, schedule, evaluation interval.
  AgentConfig agent;

  // The run stops at the end of the first episode at which either budget is reached (0: no budget
  // of that kind; at least one is needed), followed by the evaluation episode if one is due then.
  std::int64_t environment_step_budget = 0;
  std::int64_t gradient_step_budget = 0;

  std::string output_dir;        // created if missing
  int checkpoint_interval = 20;  // episodes between checkpoints (0: only at the end)
  // Continue from output_dir's checkpoint (rows after it are dropped from the CSV) or, without
  // one, start afresh; a run whose done marker shows the budgets met is not run again (a larger
  // budget continues it). Without resume the directory's files are replaced.
  bool resume = false;
  bool progress = true;          // a line per episode on the progress stream
  // The command line that made this config (experiment_arguments.h), saved with the run so that
  // its checkpoint can be read back with the same config later; empty: not saved.
  std::vector<std::string> arguments;

  // Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;
};

// The files of a run, relative to its output directory.
struct ExperimentFiles {
  static constexpr const char* kCurve = "learning_curve.csv";
  static constexpr const char* kCheckpoint = "checkpoint.bin";
  static constexpr const char* kConfig = "config.txt";
  static constexpr const char* kDone = "done";
  static constexpr const char* kArguments = "arguments.txt";
};

struct ExperimentResult {
  bool already_done = false;          // resume found the done marker: nothing was run
  bool resumed = false;               // continued from a checkpoint
  std::int64_t gradient_steps = 0;
  std::int64_t environment_steps = 0;
  std::int64_t episodes = 0;
  double last_episode_return = 0;     // NaN when none
  double last_evaluation_return = 0;  // the last evaluation block's mean return; NaN when none
  double wall_seconds = 0;            // of this invocation
  double environment_steps_per_second = 0;  // training and evaluation steps over wall_seconds
  double gradient_steps_per_second = 0;     // this invocation's updates over wall_seconds
};

// The flags and reward of an environment step as the agent takes them.
StepInfo toStepInfo(const quadruped_sim::TimeStep& step);

// The sagittal mirror of env in the learner's terms (quadruped_symmetry::deriveMoveMirror from the
// URDF shipped with quadruped_sim).
MpoMirror moveMirror(const quadruped_sim::MoveEnv& env);

// Runs (or resumes) one training run; progress lines go to progress. Throws std::runtime_error or
// std::invalid_argument naming the file or field when the run cannot start or a file cannot be
// written.
ExperimentResult runExperiment(const ExperimentConfig& config, std::ostream& progress);

// Keeps the header and the rows of path whose "episode" column is at most episodes (rewritten
// atomically): a resumed run drops the rows written after its checkpoint. No-op without the file.
// Throws std::runtime_error naming the file when it has no episode column.
void truncateCurve(const std::string& path, std::int64_t episodes);

}  // namespace quadruped_mpo
