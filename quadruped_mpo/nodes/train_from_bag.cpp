// MPO trained from a recorded bag instead of a sim (no master needed):
//   rosrun quadruped_mpo train_from_bag --bag run.bag --output-dir DIR [train_move's options]
//       [--step-topic /step] [--action-topic /action]
// The bag is what record.launch writes during a lockstep training run: the sim's bundled steps
// and the learner's answers. They fill the replay exactly as they did live (bag_feed.h), and the
// agent's schedule runs its gradient steps as the data streams in: with the live run's options
// (seed, batch, networks, ratio) this repeats the live run's learning curve. --env-steps, if given,
// stops at the first episode end at or past it; by default the whole bag is used.
// Writes learning_curve.csv, config.txt, arguments.txt, checkpoint.bin (every
// --checkpoint-interval episodes and at the end) and done. Exit status 0, 1 on failure, 2 for bad
// arguments.
#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bag_feed.h"
#include "quadruped_common/atomic_file.h"
#include "quadruped_common/csv_writer.h"
#include "quadruped_mpo/experiment_arguments.h"
#include "quadruped_symmetry/move_mirror.h"

namespace {

constexpr const char* kUsage =
    "usage: train_from_bag --bag FILE --output-dir DIR [--step-topic /step] [--action-topic /action] [options]\n"
    "  --bag FILE                   a bag of record.launch (steps and actions of a lockstep run)\n"
    "  --step-topic T               the sim's bundled steps in the bag (/step)\n"
    "  --action-topic T             the learner's answers in the bag (/action)\n"
    "  --env-steps N                stop at the first episode end at or past N training steps (all)\n"
    "and the agent's options of train_move (--condition, --seed, --batch-size, --policy-layers, ...):\n";

struct BagArguments {
  std::string bag;
  std::string step_topic = "/step";
  std::string action_topic = "/action";
  quadruped_mpo::ExperimentArguments experiment;
};

BagArguments parseArguments(const std::vector<std::string>& arguments) {
  BagArguments parsed;
  std::vector<std::string> rest;
  bool budget = false;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& arg = arguments[i];
    const bool ours = arg == "--bag" || arg == "--step-topic" || arg == "--action-topic";
    if (ours && i + 1 >= arguments.size()) throw std::invalid_argument("'" + arg + "' needs a value");
    if (arg == "--bag") parsed.bag = arguments[++i];
    else if (arg == "--step-topic") parsed.step_topic = arguments[++i];
    else if (arg == "--action-topic") parsed.action_topic = arguments[++i];
    else if (arg == "--resume") throw std::invalid_argument("--resume is not supported: a bag run starts afresh");
    else if (arg == "--task" || arg == "--episode-steps") throw std::invalid_argument(arg + " is the bag's, not an option here");
    else {
      budget = budget || arg == "--env-steps" || arg == "--gradient-steps";
      rest.push_back(arg);
    }
  }
  // No budget: the whole bag.
  if (!budget) rest.insert(rest.end(), {"--env-steps", std::to_string(std::numeric_limits<std::int64_t>::max())});
  parsed.experiment = quadruped_mpo::parseExperimentArguments(rest);
  if (!parsed.experiment.help && parsed.bag.empty()) throw std::invalid_argument("--bag is missing");
  return parsed;
}

int run(const BagArguments& args, const std::vector<std::string>& command_line) {
  const quadruped_mpo::ExperimentConfig& config = args.experiment.config;
  const std::string dir = config.output_dir;
  std::filesystem::create_directories(dir);
  const std::string checkpoint = dir + "/" + quadruped_mpo::ExperimentFiles::kCheckpoint;
  std::remove((dir + "/" + quadruped_mpo::ExperimentFiles::kDone).c_str());

  // The agent, with the mirror of the shipped URDF (the symmetry node's), as train_move's.
  const quadruped_symmetry::SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror();
  quadruped_mpo::Agent agent(config.agent, quadruped_mpo::MpoMirror{mirror.observation, mirror.action});
  std::ostringstream description;
  description << "bag=" << args.bag << "\nstep_topic=" << args.step_topic << "\naction_topic=" << args.action_topic
              << "\ncondition=" << quadruped_mpo::toString(config.condition) << '\n'
              << quadruped_mpo::describe(agent.config());
  quadruped_common::writeFileAtomically(dir + "/" + quadruped_mpo::ExperimentFiles::kConfig, description.str());
  std::string saved_arguments;
  for (const std::string& argument : command_line) saved_arguments += argument + "\n";
  quadruped_common::writeFileAtomically(dir + "/" + quadruped_mpo::ExperimentFiles::kArguments, saved_arguments);
  quadruped_common::CsvWriter curve(dir + "/" + quadruped_mpo::ExperimentFiles::kCurve,
                                    quadruped_mpo::statisticsColumns(), /*append=*/false);

  // Every episode of the bag, a row each; checkpoints as train_move writes them.
  const auto after_episode = [&]() {
    quadruped_mpo::StatisticsRow row;
    while (agent.popRow(&row)) {
      curve.writeRow(quadruped_mpo::statisticsValues(row));
      if (config.progress) {
        std::cout << "train_from_bag: episode " << row.episode << (row.evaluation ? " eval " : " train ")
                  << " env_steps " << row.environment_steps << "  grad_steps " << row.gradient_step << "  return "
                  << (row.evaluation ? row.evaluation_return : row.episode_return) << "  replay " << row.replay_size
                  << '\n';
      }
    }
    if (config.checkpoint_interval > 0 && agent.episodes() % config.checkpoint_interval == 0) agent.save(checkpoint);
    const bool budget = (config.environment_step_budget > 0 && agent.environmentSteps() >= config.environment_step_budget) ||
                        (config.gradient_step_budget > 0 && agent.gradientSteps() >= config.gradient_step_budget);
    return !budget;
  };
  const quadruped_mpo_node::BagFeedCounts counts =
      quadruped_mpo_node::feedBag(args.bag, args.step_topic, args.action_topic, &agent, after_episode);

  // The end: a checkpoint between episodes (a bag cut mid-episode leaves its last one running).
  const bool saved = agent.betweenEpisodes();
  if (saved) agent.save(checkpoint);
  std::ostringstream done;
  done << "bag=" << args.bag << "\nsteps_read=" << counts.steps_read << "\nactions_read=" << counts.actions_read
       << "\nsteps_fed=" << counts.steps_fed << "\nstale_steps=" << counts.stale_steps
       << "\nbroken_episodes=" << counts.broken_episodes << "\nunanswered_starts=" << counts.unanswered_starts
       << "\nmissing_actions=" << counts.missing_actions
       << "\nrefused_steps=" << counts.refused_steps << "\nepisodes=" << agent.episodes()
       << "\nenvironment_steps=" << agent.environmentSteps() << "\nevaluation_steps=" << agent.evaluationSteps()
       << "\ngradient_steps=" << agent.gradientSteps() << "\nreplay_size=" << agent.replaySize()
       << "\ninterrupted_episodes=" << agent.interruptedEpisodes() << "\ncheckpoint_saved=" << (saved ? "true" : "false")
       << '\n';
  quadruped_common::writeFileAtomically(dir + "/" + quadruped_mpo::ExperimentFiles::kDone, done.str());
  std::cout << "train_from_bag: " << counts.steps_fed << " of " << counts.steps_read << " steps fed ("
            << counts.stale_steps << " stale, " << counts.broken_episodes << " broken episodes, "
            << counts.missing_actions << " without a recorded action), " << agent.episodes() << " episodes, "
            << agent.gradientSteps() << " gradient steps, replay " << agent.replaySize() << " -> " << dir << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  BagArguments parsed;
  try {
    parsed = parseArguments(arguments);
  } catch (const std::invalid_argument& e) {
    std::cerr << "train_from_bag: " << e.what() << "\n" << kUsage << quadruped_mpo::kExperimentUsage;
    return 2;
  }
  if (parsed.experiment.help) {
    std::cout << kUsage << quadruped_mpo::kExperimentUsage;
    return 0;
  }
  Eigen::setNbThreads(parsed.experiment.threads);
  try {
    return run(parsed, arguments);
  } catch (const std::exception& e) {
    std::cerr << "train_from_bag: " << e.what() << "\n";
    return 1;
  }
}
