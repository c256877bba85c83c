// One training run in-process at full speed: the Move environment (quadruped_sim) driven by the
// Agent, writing a learning-curve CSV, periodic checkpoints and a "done" marker into an output
// directory, and resuming from its checkpoint. The study's grid runs many of these (run_study.py).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/core/mirror_augmentation.h"
#include "quadruped_mpo/agent/training_run.h"
#include "quadruped_sim/move_env.h"

namespace quadruped_mpo {

struct ExperimentConfig {
  quadruped_sim::Task task = quadruped_sim::Task::kWalk;
  int episode_steps = 1000;  // 1000 is the control suite's 20 s episode
  // How the policy's actions reach the actuators (quadruped_sim/action_mapping.h).
  quadruped_sim::ActionSpace action_space = quadruped_sim::MoveEnvConfig().action_space;
  // Batch size, seed (learner and episode seeds alike), networks, schedule, evaluation interval.
  AgentConfig agent;

  // The run stops at the end of the first episode at which either budget is reached (0: no budget
  // of that kind; at least one is needed), followed by the evaluation episode if one is due then.
  std::int64_t environment_step_budget = 0;
  std::int64_t gradient_step_budget = 0;

  std::string output_dir;  // created if missing
  // A checkpoint at the first episode end past every multiple of this many training env steps
  // (0: only at the end): 20 of the control suite's 1000-step episodes.
  std::int64_t checkpoint_every_steps = 20000;
  // Continue from output_dir's checkpoint (rows after it are dropped from the CSV) or, without
  // one, start afresh; a run whose done marker shows the budgets met is not run again (a larger
  // budget continues it). Without resume a directory that holds a run is refused unless overwrite
  // (then its files are replaced).
  bool resume = false;
  bool overwrite = false;
  bool progress = true;  // a line per episode on the progress stream

  // Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;
};

// The flags and reward of an environment step as the agent takes them.
StepInfo toStepInfo(const quadruped_sim::TimeStep& step);

// The sagittal mirror of env in the learner's terms (quadruped_symmetry::deriveMoveMirror from the
// URDF shipped with quadruped_sim).
MpoMirror moveMirror(const quadruped_sim::MoveEnv& env);

// The run shell's settings for this experiment: directory, start, budgets, cadence and the run's
// own entries of settings.yaml (run_settings.h).
TrainingRunConfig trainingRunConfig(const ExperimentConfig& config);

// Runs (or resumes) one training run; progress lines go to progress. Throws std::runtime_error or
// std::invalid_argument naming the file or field when the run cannot start or a file cannot be
// written.
RunSummary runExperiment(const ExperimentConfig& config, std::ostream& progress);

}  // namespace quadruped_mpo
