// MPO trained from a recorded bag instead of a sim (no master needed):
//   rosrun quadruped_mpo train_from_bag --bag run.bag --output-dir DIR [train_move's options]
//       [--step-topic /step] [--action-topic /action]
// The bag is what record.launch writes during a lockstep training run: the sim's bundled steps
// and the learner's answers. They fill the replay exactly as they did live (bag_feed.h), and the
// agent's schedule runs its gradient steps as the data streams in: with the live run's options
// (seed, batch, networks, ratio) this repeats the live run's learning curve. --env-steps, if given,
// stops at the first episode end at or past it; by default the whole bag is used.
// The run around it is train_move's (training_run.h): learning_curve.csv, settings.yaml (the
// agent's settings, and the bag and its topics under run:), checkpoint.bin (every
// --checkpoint-every env steps and at the end) and done. Exit status 0, 1 on failure, 2 for bad
// arguments.
#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bag_feed.h"
#include "bag_recorder.h"
#include "quadruped_mpo/experiment/experiment_arguments.h"
#include "quadruped_mpo/experiment/run_settings.h"
#include "quadruped_mpo/agent/training_run.h"
#include "quadruped_symmetry/move_mirror.h"

namespace {

constexpr const char* kUsage =
    "usage: train_from_bag --bag FILE --output-dir DIR [--step-topic /step] [--action-topic /action] [options]\n"
    "  --bag FILE                   a learner's own recording (train.launch record:=true: every step and\n"
    "                               action, and the run's settings, so no other option is needed) or a\n"
    "                               bag of record.launch (steps and actions of a lockstep run)\n"
    "  --step-topic T               the sim's bundled steps in the bag (/step)\n"
    "  --action-topic T             the learner's answers in the bag (/action)\n"
    "  --env-steps N                stop at the first episode end at or past N training steps (all)\n"
    "and the agent's options of train_move (--condition, --seed, --batch-size, --policy-layers, ...):\n";

struct BagArguments {
  std::string bag;
  std::string step_topic = "/step";
  std::string action_topic = "/action";
  quadruped_mpo::ExperimentArguments experiment;
  bool from_bag_settings = false;  // the bag carried the live run's settings
};

BagArguments parseArguments(const std::vector<std::string>& arguments) {
  BagArguments parsed;
  std::vector<std::string> given;
  bool budget = false;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& arg = arguments[i];
    const bool ours = arg == "--bag" || arg == "--step-topic" || arg == "--action-topic";
    if (ours && i + 1 >= arguments.size()) throw std::invalid_argument("'" + arg + "' needs a value");
    if (arg == "--bag") parsed.bag = arguments[++i];
    else if (arg == "--step-topic") parsed.step_topic = arguments[++i];
    else if (arg == "--action-topic") parsed.action_topic = arguments[++i];
    else if (arg == "--resume") throw std::invalid_argument("--resume is not supported: a bag run starts afresh (--overwrite replaces a run)");
    else if (arg == "--task" || arg == "--episode-steps") throw std::invalid_argument(arg + " is the bag's, not an option here");
    else {
      given.push_back(arg);
    }
  }
  // The live run's directory is in the bag's arguments: never write there by default.
  bool output_dir = false;
  for (const std::string& arg : given) output_dir = output_dir || arg == "--output-dir" || arg == "--help" || arg == "-h";
  if (!output_dir) throw std::invalid_argument("--output-dir is missing");
  // A learner's own recording carries its settings (its agent's and its budgets): the options
  // given here change them, so the bag alone repeats the run.
  quadruped_mpo::ExperimentConfig start;
  const std::string settings = parsed.bag.empty() ? "" : quadruped_mpo_node::bagSettings(parsed.bag);
  if (!settings.empty()) {
    start = quadruped_mpo::experimentSettings(
        settings, "bag '" + parsed.bag + "' " + quadruped_mpo_node::BagRecorder::kSettingsTopic);
    parsed.from_bag_settings = true;
  }
  for (const std::string& arg : given) budget = budget || arg == "--env-steps" || arg == "--gradient-steps";
  // No budget: the whole bag.
  if (!budget && start.environment_step_budget == 0 && start.gradient_step_budget == 0) {
    start.environment_step_budget = std::numeric_limits<std::int64_t>::max();
  }
  parsed.experiment = quadruped_mpo::parseExperimentArguments(given, start);
  if (!parsed.experiment.help && parsed.bag.empty()) throw std::invalid_argument("--bag is missing");
  return parsed;
}

int run(const BagArguments& args) {
  const quadruped_mpo::ExperimentConfig& config = args.experiment.config;

  // The agent, with the mirror of the shipped URDF (the symmetry node's), as train_move's, and
  // the run around it; a bag run starts afresh.
  const quadruped_symmetry::SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror();
  quadruped_mpo::Agent agent(config.agent, quadruped_mpo::MpoMirror{mirror.observation, mirror.action});
  quadruped_mpo::TrainingRunConfig run_config = quadruped_mpo::trainingRunConfig(config);
  run_config.start = quadruped_mpo::RunStart::kFresh;
  run_config.start_options = "--overwrite replaces it; a bag run starts afresh";
  run_config.settings = {{"bag", args.bag}, {"step_topic", args.step_topic}, {"action_topic", args.action_topic}};
  quadruped_mpo::TrainingRun::LineSink lines;
  if (config.progress) lines = [](const std::string& line) { std::cout << "train_from_bag: " << line << '\n'; };
  quadruped_mpo::TrainingRun run(run_config, &agent, lines);
  run.open();

  // Every episode of the bag, its rows and checkpoints as train_move writes them.
  if (args.from_bag_settings) std::cout << "train_from_bag: the live run's settings from the bag's " << quadruped_mpo_node::BagRecorder::kSettingsTopic << '\n';
  const quadruped_mpo_node::BagFeedCounts counts =
      quadruped_mpo_node::feedBag(args.bag, args.step_topic, args.action_topic, &agent, [&run] { return run.afterEpisode(); });

  // The end; a bag cut mid-episode leaves its last one running, which ends as an interrupted one.
  const auto count = [](std::uint64_t n) { return std::to_string(n); };
  run.finish("the bag's end or the budget",
             {{"bag", args.bag}, {"steps_read", count(counts.steps_read)}, {"actions_read", count(counts.actions_read)},
              {"steps_fed", count(counts.steps_fed)}, {"stale_steps", count(counts.stale_steps)},
              {"broken_episodes", count(counts.broken_episodes)}, {"unanswered_starts", count(counts.unanswered_starts)},
              {"missing_actions", count(counts.missing_actions)}, {"refused_steps", count(counts.refused_steps)}});
  std::cout << "train_from_bag: " << counts.steps_fed << " of " << counts.steps_read << " steps fed ("
            << counts.stale_steps << " stale, " << counts.broken_episodes << " broken episodes, "
            << counts.missing_actions << " without a recorded action, " << counts.foreign_steps
            << " reached by another action than the recorded one), " << agent.episodes() << " episodes, "
            << agent.gradientSteps() << " gradient steps, replay " << agent.replaySize() << " -> "
            << config.output_dir << '\n';
  // Gaps in the step stream and steps without their recorded answer are what a recorder lost.
  const std::uint64_t dropped = counts.broken_episodes + counts.missing_actions;
  if (dropped > 0) {
    std::cout << "train_from_bag: the recording dropped " << dropped << " messages (" << counts.broken_episodes
              << " gaps in the steps, " << counts.missing_actions
              << " steps without their action): this run is not the live one\n";
  } else {
    std::cout << "train_from_bag: the recording is complete (every step and its action)\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  BagArguments parsed;
  try {
    parsed = parseArguments(arguments);
  } catch (const std::invalid_argument& e) {
    std::cerr << "train_from_bag: " << e.what() << "\n" << kUsage << quadruped_mpo::experimentUsage();
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "train_from_bag: " << e.what() << "\n";  // the bag cannot be read for its settings
    return 1;
  }
  if (parsed.experiment.help) {
    std::cout << kUsage << quadruped_mpo::experimentUsage();
    return 0;
  }
  Eigen::setNbThreads(parsed.experiment.threads);
  try {
    quadruped_mpo::setProductPrecision(parsed.experiment.matmul_precision);
  } catch (const std::runtime_error& e) {
    std::cerr << "train_from_bag: --matmul-precision " << quadruped_mpo::productPrecisionName(parsed.experiment.matmul_precision) << ": " << e.what() << "\n";
    return 2;
  }
  try {
    return run(parsed);
  } catch (const quadruped_mpo::ExistingRun& e) {
    std::cerr << "train_from_bag: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "train_from_bag: " << e.what() << "\n";
    return 1;
  }
}
