// The learner node's parameters, ros_controllers style: its own (the table forEachLearnerParam)
// and every hyper-parameter of the agent (the field table's fields by their own names,
// agent_fields.h) are private parameters with the project's defaults, read by the nodes' one
// reader (quadruped_common/param_reader.h), each value logged.
#pragma once

#include <ros/ros.h>

#include "quadruped_common/param_reader.h"
#include "quadruped_common/param_table.h"

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "quadruped_mpo/agent/agent_config.h"
#include "quadruped_mpo/agent/training_run.h"

namespace quadruped_mpo_node {

using quadruped_common::ParamReader;

// The node's own parameters, with their defaults (forEachLearnerParam says what each means); the
// agent's hyper-parameters are the field table's (agent_fields.h), read by readAgentConfig.
struct LearnerNodeConfig {
  std::string preset = "default";
  std::string condition = "normal";
  std::string mode = "lockstep";
  std::vector<std::string> sim_namespaces{""};
  std::string mirror_map_topic = "mirror_map";
  bool use_mirror = true;
  std::string checkpoint_dir = "learner";
  std::string csv_path;
  std::string resume;
  bool overwrite = false;
  int checkpoint_every_steps = static_cast<int>(quadruped_mpo::TrainingRunConfig().checkpoint_every_steps);
  int max_environment_steps = 0;
  int max_gradient_steps = 0;
  bool learning = true;
  double statistics_period = 1.0;
  int threads = 1;
  std::string matmul_precision = "float32";
  int wait_for_subscribers = 0;
  int action_subscribers = 1;
  double answer_timeout = 10.0;
  double shutdown_grace = 5.0;
  std::string record_bag;
  std::vector<std::string> record_topics;

  // Throws std::invalid_argument naming the first bad parameter and its value.
  void validate() const;
};

// The table: each node parameter's name, meaning and own check, in --help's order.
template <typename Config, typename Visitor>
void forEachLearnerParam(Config& c, Visitor&& visit) {
  using quadruped_common::ParamCheck;
  using quadruped_common::ParamInfo;
  visit(ParamInfo{"preset", "default | paper: the agent's values that the other parameters change (presets.h)"},
        c.preset);
  visit(ParamInfo{"condition", "normal | augmented | mirror_loss | equivariant (MpoConfig::condition)"}, c.condition);
  visit(ParamInfo{"mode", "lockstep (gradient steps before each answer) | pipelined (the same steps on a worker, after the answer) | free (on a learner thread)"}, c.mode);
  visit(ParamInfo{"sim_namespaces", "the sims, one actor each ('' is the node's own namespace)", ParamCheck::kNotEmpty},
        c.sim_namespaces);
  visit(ParamInfo{"mirror_map_topic", "the symmetry node's map", ParamCheck::kNotEmpty}, c.mirror_map_topic);
  visit(ParamInfo{"use_mirror",
                  "wait for the mirror map in the normal condition too (it only feeds policy_mirror_error\n"
                  "      there, as in the in-process runner); the other conditions always need it"},
        c.use_mirror);
  visit(ParamInfo{"checkpoint_dir", "the run's directory; relative: the node's working directory (ROS_HOME)",
                  ParamCheck::kNotEmpty},
        c.checkpoint_dir);
  visit(ParamInfo{"csv_path", "the learning curve ('': <checkpoint_dir>/learning_curve.csv)"}, c.csv_path);
  visit(ParamInfo{"resume", "'': a fresh run; auto: checkpoint_dir's if present; or a checkpoint file"}, c.resume);
  visit(ParamInfo{"overwrite", "a fresh run replaces one in checkpoint_dir (else it is refused)"}, c.overwrite);
  visit(ParamInfo{"checkpoint_every_steps", "env steps between checkpoints", ParamCheck::kNonNegative},
        c.checkpoint_every_steps);
  visit(ParamInfo{"max_environment_steps", "stop after the episode that reaches it (0: no limit)",
                  ParamCheck::kNonNegative},
        c.max_environment_steps);
  visit(ParamInfo{"max_gradient_steps", "the same for gradient steps (0: no limit)", ParamCheck::kNonNegative},
        c.max_gradient_steps);
  visit(ParamInfo{"learning", "false: act and store only (benchmarks)"}, c.learning);
  visit(ParamInfo{"statistics_period", "s (wall) between periodic statistics; 0: one per episode only",
                  ParamCheck::kNonNegative},
        c.statistics_period);
  visit(ParamInfo{"threads", "Eigen/OpenMP threads of the learner's products", ParamCheck::kPositive}, c.threads);
  visit(ParamInfo{"matmul_precision", "float32 | float32_onednn | float32_mixed | bfloat16 (product_precision.h; oneDNN; float32_mixed also OpenBLAS; bfloat16 needs avx512_bf16)"},
        c.matmul_precision);
  visit(ParamInfo{"wait_for_subscribers", "hold the first episode until this many listen to statistics",
                  ParamCheck::kNonNegative},
        c.wait_for_subscribers);
  visit(ParamInfo{"action_subscribers", "... and until this many listen to each sim's actions (+1: a recorder)",
                  ParamCheck::kPositive},
        c.action_subscribers);
  visit(ParamInfo{"answer_timeout", "s (wall) without a step after an answer before resending; 0: never",
                  ParamCheck::kNonNegative},
        c.answer_timeout);
  visit(ParamInfo{"shutdown_grace", "s (wall) a signal waits for the running episode to end", ParamCheck::kNonNegative},
        c.shutdown_grace);
  visit(ParamInfo{"record_bag", "'': none; else every step handled and action sent, to this bag"}, c.record_bag);
  visit(ParamInfo{"record_topics",
                  "with record_bag: these topics too, as they arrive (any type; e.g. /clock,/tf,/tf_static,\n"
                  "      joint_states for a replay in rviz); empty: none"},
        c.record_topics);
}

// "0.125 gradient steps per env step", "gradient steps on a learner thread" or "no gradient steps".
std::string scheduleText(bool learning, const quadruped_mpo::AgentConfig& config);

// --help: the node's parameters (forEachLearnerParam), then the agent's (the field table's names,
// defaults, help).
std::string learnerUsage();

// The node's parameters; validated.
LearnerNodeConfig readNodeConfig(ParamReader* reader);

// The run shell's settings for the node's run: the files of ~checkpoint_dir, ~resume, the
// budgets, the cadence, and the node's own entries of settings.yaml (the sims, ~learning).
quadruped_mpo::TrainingRunConfig nodeRunConfig(const LearnerNodeConfig& node, const std::string& sim_names);

// The agent's config: node.preset gives the values the others start from, then every field of the
// table (agent_fields.h) from its private parameter, then node.condition and node.mode (the
// schedule). Validated: std::invalid_argument names the first bad parameter and its value.
quadruped_mpo::AgentConfig readAgentConfig(ParamReader* reader, const LearnerNodeConfig& node);

}  // namespace quadruped_mpo_node
