// The learner node's parameters, ros_controllers style: every hyper-parameter of the agent (the
// table's fields by their own names, agent_fields.h) is a private parameter with the project's
// default, read by the nodes' one reader (quadruped_common/param_reader.h), each value logged.
#pragma once

#include <ros/ros.h>

#include "quadruped_common/param_reader.h"

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "quadruped_mpo/agent/agent_config.h"
#include "quadruped_mpo/agent/training_run.h"

namespace quadruped_mpo_node {

using quadruped_common::ParamReader;

// The node's own parameters (the agent's are read by readAgentConfig; the run's files, budgets and
// checkpoint cadence go to the run shell, training_run.h).
struct LearnerNodeConfig {
  std::vector<std::string> sim_namespaces{""};  // "" is the node's own namespace
  std::string mirror_map_topic = "mirror_map";
  // Wait for the mirror map in the normal condition too (it only feeds policy_mirror_error there,
  // as in the in-process runner); the other conditions always need it.
  bool use_mirror = true;
  std::string checkpoint_dir = "learner";  // the run's directory; relative: the node's working directory (ROS_HOME)
  std::string csv_path;                    // "": <checkpoint_dir>/learning_curve.csv
  std::string resume;                      // "": a fresh run; "auto": checkpoint_dir's if present; or a file
  bool overwrite = false;                  // a fresh run replaces one in checkpoint_dir (else it is refused)
  int checkpoint_every_steps = static_cast<int>(quadruped_mpo::TrainingRunConfig().checkpoint_every_steps);
  int max_environment_steps = 0;           // stop after the episode that reaches it (0: no limit)
  int max_gradient_steps = 0;              // the same for gradient steps (0: no limit)
  bool learning = true;                    // false: act and store only (benchmarks)
  double statistics_period = 1.0;          // s (wall) between periodic statistics; 0: one per episode only
  int threads = 1;                         // Eigen/OpenMP threads of the learner's products
  std::string matmul_precision = "float32";  // float32 | bfloat16 (product_precision.h; needs avx512_bf16)
  int wait_for_subscribers = 0;            // hold the first episode until this many listen to statistics
  int action_subscribers = 1;              // ... and until this many listen to each sim's actions (+1: a recorder)
  double shutdown_grace = 5.0;             // s (wall) a signal waits for the running episode to end
  double answer_timeout = 10.0;            // s (wall) without a step after an answer before resending; 0: never
  std::string record_bag;                  // "": none; else every step handled and action sent, to this bag
  std::vector<std::string> record_topics;  // with record_bag: these topics too, as they arrive (any type; e.g.
                                           // /clock,/tf,/tf_static,joint_states for a replay in rviz); empty: none

  // Throws std::invalid_argument naming the first bad parameter and its value.
  void validate() const;
};

// "0.125 gradient steps per env step", "gradient steps on a learner thread" or "no gradient steps".
std::string scheduleText(bool learning, const quadruped_mpo::AgentConfig& config);

// --help: the node's parameters, then the agent's (the field table's names, defaults, help).
std::string learnerUsage();

// The node's parameters; validated.
LearnerNodeConfig readNodeConfig(ParamReader* reader);

// The run shell's settings for the node's run: the files of ~checkpoint_dir, ~resume, the
// budgets, the cadence, and the node's own entries of settings.yaml (the sims, ~learning).
quadruped_mpo::TrainingRunConfig nodeRunConfig(const LearnerNodeConfig& node, const std::string& sim_names);

// The agent's config from the private parameters of pnh: ~preset (default | paper) gives the values
// the others start from, then every field of the table (agent_fields.h), then
// ~condition (normal | augmented | mirror_loss | equivariant: MpoConfig::condition) and ~mode (lockstep | free: the schedule).
// Validated: std::invalid_argument names the first bad parameter and its value.
quadruped_mpo::AgentConfig readAgentConfig(ParamReader* reader);

}  // namespace quadruped_mpo_node
