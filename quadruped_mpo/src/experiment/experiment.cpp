#include "quadruped_mpo/experiment/experiment.h"

#include <ostream>
#include <stdexcept>
#include <vector>

#include "quadruped_mpo/agent/checkpoint_config.h"
#include "quadruped_mpo/experiment/run_settings.h"
#include "quadruped_symmetry/move_mirror.h"

namespace quadruped_mpo {


void ExperimentConfig::validate() const {
  agent.validate();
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
  if (checkpoint_every_steps < 0) {
    throw std::invalid_argument("ExperimentConfig.checkpoint_every_steps = " + std::to_string(checkpoint_every_steps) +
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

TrainingRunConfig trainingRunConfig(const ExperimentConfig& config) {
  TrainingRunConfig run;
  run.output_dir = config.output_dir;
  run.start = config.resume ? RunStart::kResume : RunStart::kFresh;
  run.overwrite = config.overwrite;
  run.start_options = "--resume continues it, --overwrite replaces it";
  run.environment_step_budget = config.environment_step_budget;
  run.gradient_step_budget = config.gradient_step_budget;
  run.checkpoint_every_steps = config.checkpoint_every_steps;
  run.settings = experimentRunSettings(config);
  return run;
}

RunSummary runExperiment(const ExperimentConfig& config_in, std::ostream& progress) {
  config_in.validate();
  ExperimentConfig config = config_in;

  // Environment, mirror, agent, and the run around them (fresh, resumed or done already).
  quadruped_sim::MoveEnvConfig env_config;
  env_config.task = config.task;
  env_config.episode_steps = config.episode_steps;
  env_config.action_space = config.action_space;
  quadruped_sim::MoveEnv env(env_config);
  // A resumed run goes on with the settings its checkpoint was made with.
  const std::string resume_from = TrainingRun::resumeSource(trainingRunConfig(config));
  if (!resume_from.empty()) {
    std::vector<std::string> taken;
    config.agent = checkpointConfig(resume_from, config.agent, &taken);
    for (const std::string& field : taken) {
      if (config.progress) progress << "train_move: the checkpoint's " << field << '\n';
    }
  }
  Agent agent(config.agent, moveMirror(env));
  TrainingRun::LineSink lines;
  if (config.progress) lines = [&progress](const std::string& line) { progress << line << '\n' << std::flush; };
  TrainingRun run(trainingRunConfig(config), &agent, lines);
  if (!run.open()) return run.summary();  // done already
  if (config.progress) {
    progress << "train_move: " << quadruped_sim::toString(config.task) << ", " << toString(config.agent.mpo.condition)
             << ", batch " << config.agent.mpo.batch_size << ", seed " << config.agent.mpo.seed << ", "
             << config.agent.learner_steps_per_env_step << " gradient steps per env step -> "
             << config.output_dir
             << (run.resumed() ? " (resumed at episode " + std::to_string(agent.episodes()) + ")" : std::string()) << '\n';
  }

  // Episodes until a budget is reached (and the evaluation block then running is complete).
  quadruped_sim::TimeStep step;
  std::vector<double> action(quadruped_sim::MoveEnv::kActionSize);
  while (!run.finished()) {
    // The episode's seed as the agent gives it (and the ROS learner node asks the sim for).
    step = env.reset(agent.nextEpisodeSeed());
    const Eigen::VectorXf* next = &agent.observe(step.observation.data(), static_cast<int>(step.observation.size()),
                                                 toStepInfo(step));
    while (!step.last) {
      for (int i = 0; i < quadruped_sim::MoveEnv::kActionSize; ++i) action[i] = (*next)(i);
      env.step(&step, action.data(), quadruped_sim::MoveEnv::kActionSize);
      next = &agent.observe(step.observation.data(), static_cast<int>(step.observation.size()), toStepInfo(step));
    }
    run.afterEpisode();
  }
  return run.finish("the budget was reached");
}

}  // namespace quadruped_mpo
