// The command line of a training run (train_move's, train_from_bag's), parsed into an
// ExperimentConfig.
#pragma once

#include <string>
#include <vector>

#include "quadruped_mpo/experiment/experiment.h"
#include "quadruped_mpo/core/product_precision.h"

namespace quadruped_mpo {

// train_move's options, one per line, for --help: the run's, then every agent field's (agent_fields.h).
std::string experimentUsage();

struct ExperimentArguments {
  ExperimentConfig config;
  int threads = 1;     // Eigen/OpenMP threads of the learner
  ProductPrecision matmul_precision = ProductPrecision::kFloat32;  // of the networks' large products
  bool help = false;   // --help was given
  // One line per older spelling of a flag that was given ("--target-period is an older spelling of
  // --target-update-period"): the driver shows them.
  std::vector<std::string> warnings;
};

// Parses arguments (argv without the program name), which change start (train_from_bag's: a
// learner bag's settings; --preset replaces its agent config). Throws std::invalid_argument naming
// the bad argument or value; the config is validated unless help is set.
ExperimentArguments parseExperimentArguments(const std::vector<std::string>& arguments,
                                             const ExperimentConfig& start = ExperimentConfig());

// The arguments of a run directory's arguments.txt (RunFiles::kArguments, one per line).
// Throws std::runtime_error naming the file when it is missing.
std::vector<std::string> readRunArguments(const std::string& run_dir);

}  // namespace quadruped_mpo
