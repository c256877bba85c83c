// The policy of a run's checkpoint as a small policy file a robot can load without the suite
// (policy_file.h; the format in quadruped_mpo/doc/policy_file.md):
//   rosrun quadruped_mpo export_policy --checkpoint DIR/checkpoint.bin --output FILE [--task walk|run]
// The config comes from the run (settings.yaml beside the checkpoint, the checkpoint's own
// settings); --task overrides it as evaluate's does. evaluate and policy_player read the file as
// they read a checkpoint. Exit status 0, 1 when the run cannot be read or the file written, 2 for
// bad arguments.
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "quadruped_mpo/experiment/policy_evaluation.h"
#include "quadruped_mpo/core/mpo_fields.h"
#include "quadruped_mpo/experiment/policy_file.h"

namespace {

constexpr const char* kUsage = "usage: export_policy --checkpoint FILE --output FILE [--task walk|run]\n";

}  // namespace

int main(int argc, char** argv) {
  std::string checkpoint, output;
  std::optional<quadruped_sim::Task> task;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        std::cout << kUsage;
        return 0;
      }
      if (i + 1 >= argc) throw std::invalid_argument("'" + arg + "' needs a value or is unknown");
      const std::string value = argv[++i];
      if (arg == "--checkpoint") checkpoint = value;
      else if (arg == "--output") output = value;
      else if (arg == "--task") task = quadruped_sim::parseTask(value);
      else throw std::invalid_argument("unknown argument '" + arg + "'");
    }
    if (checkpoint.empty()) throw std::invalid_argument("--checkpoint is missing");
    if (output.empty()) throw std::invalid_argument("--output is missing");
  } catch (const std::invalid_argument& e) {
    std::cerr << "export_policy: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    const quadruped_mpo::LoadedRun run = quadruped_mpo::loadRun(checkpoint, task);
    const quadruped_mpo::PolicyFile file = quadruped_mpo::policyFileOf(run);
    quadruped_mpo::writePolicyFile(output, file);
    std::cout << "export_policy: " << checkpoint << " -> " << output << " (" << quadruped_sim::toString(run.config.task)
              << ", " << quadruped_mpo::toString(run.config.agent.mpo.condition) << ", policy "
              << quadruped_mpo::fieldText(file.policy_layers) << ", " << file.parameters.size() << " parameters, "
              << run.environment_steps << " env steps, " << run.gradient_steps << " gradient steps)\n";
  } catch (const std::exception& e) {
    std::cerr << "export_policy: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
