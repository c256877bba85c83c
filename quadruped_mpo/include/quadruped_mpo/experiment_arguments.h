// The command line of a training run (train_move's), parsed into an ExperimentConfig. A run saves
// its arguments (ExperimentFiles::kArguments) so that tools reading its checkpoint later
// (gait_symmetry) rebuild exactly the config the checkpoint was written with.
#pragma once

#include <string>
#include <vector>

#include "quadruped_mpo/experiment.h"

namespace quadruped_mpo {

// train_move's options, one per line, for --help.
extern const char* const kExperimentUsage;

struct ExperimentArguments {
  ExperimentConfig config;
  int threads = 1;     // Eigen/OpenMP threads of the learner
  bool help = false;   // --help was given
};

// Parses arguments (argv without the program name). Throws std::invalid_argument naming the bad
// argument or value; the config is validated unless help is set.
ExperimentArguments parseExperimentArguments(const std::vector<std::string>& arguments);

// The arguments of a run directory's saved command line (ExperimentFiles::kArguments, one per
// line). Throws std::runtime_error naming the file when it is missing.
std::vector<std::string> readRunArguments(const std::string& run_dir);

}  // namespace quadruped_mpo
