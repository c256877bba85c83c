// One MPO training run on the Move task in-process at full speed (no ROS):
//   rosrun quadruped_mpo train_move --task walk --condition augmented --batch-size 256 --seed 0 \
//       --env-steps 200000 --output-dir results/walk_augmented_b256_s0 [--resume]
// Writes learning_curve.csv (a row per episode), checkpoint.bin, settings.yaml and, at the end,
// done. Exit status 0 when the run finished (or was done already), 1 when it failed, 2
// for bad arguments (an output directory that holds a run, without --resume or --overwrite).
#include <Eigen/Core>

#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_mpo/experiment/experiment_arguments.h"

int main(int argc, char** argv) {
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  quadruped_mpo::ExperimentArguments parsed;
  try {
    parsed = quadruped_mpo::parseExperimentArguments(arguments);
  } catch (const std::invalid_argument& e) {
    std::cerr << "train_move: " << e.what() << "\n" << quadruped_mpo::experimentUsage();
    return 2;
  }
  if (parsed.help) {
    std::cout << quadruped_mpo::experimentUsage();
    return 0;
  }
  for (const std::string& warning : parsed.warnings) std::cerr << "train_move: " << warning << "\n";

  // Parallel runs of a grid each take one core: the learner's products follow --threads.
  Eigen::setNbThreads(parsed.threads);
  try {
    quadruped_mpo::setProductPrecision(parsed.matmul_precision);
  } catch (const std::runtime_error& e) {
    std::cerr << "train_move: --matmul-precision " << quadruped_mpo::productPrecisionName(parsed.matmul_precision) << ": " << e.what() << "\n";
    return 2;
  }
  try {
    quadruped_mpo::runExperiment(parsed.config, std::cout);
  } catch (const quadruped_mpo::ExistingRun& e) {
    std::cerr << "train_move: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "train_move: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
