// The Move task's names, speeds and configuration checks.
#include <stdexcept>
#include <string>

#include "quadruped_sim/move_env.h"

namespace quadruped_sim {

Task parseTask(const std::string& name) {
  if (name == "walk") return Task::kWalk;
  if (name == "run") return Task::kRun;
  throw std::invalid_argument("unknown Move task '" + name + "' (expected 'walk' or 'run')");
}

const char* toString(Task task) { return task == Task::kRun ? "run" : "walk"; }

double desiredSpeed(Task task) { return task == Task::kRun ? 5.0 : 0.5; }

void MoveEnvConfig::validate() const {
  if (episode_steps < 1) {
    throw std::invalid_argument("MoveEnvConfig.episode_steps must be >= 1, got " + std::to_string(episode_steps));
  }
  if (physics_steps_per_control < 1) {
    throw std::invalid_argument("MoveEnvConfig.physics_steps_per_control must be >= 1, got " +
                                std::to_string(physics_steps_per_control));
  }
}

}  // namespace quadruped_sim
