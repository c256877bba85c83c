// The agent's own hyper-parameters (AgentConfig's, after MpoConfig's in mpo_fields.h), declared
// once, and what is made from the whole table: the usage texts.
#pragma once

#include <string>
#include <type_traits>

#include "quadruped_mpo/agent/agent_config.h"
#include "quadruped_mpo/core/mpo_fields.h"

namespace quadruped_mpo {

// The same for AgentConfig's own fields, after mpo's. The schedule (~mode lockstep|free) has no
// entry: it is an enum and a property of the driver, named in describe() apart.
template <typename Config, typename Visitor>
void forEachAgentOwnField(Config& c, Visitor&& visit) {
  static_assert(std::is_same_v<std::remove_const_t<Config>, AgentConfig>, "an AgentConfig");
  visit(FieldInfo{"learner_steps_per_env_step", nullptr, "gradient steps per env step, whatever the batch size",
                  FieldCheck::kPositive},
        c.learner_steps_per_env_step);
  visit(FieldInfo{"evaluation_interval", "--eval-interval", "evaluation after every K training episodes (0: none)",
                  FieldCheck::kNonNegative},
        c.evaluation_interval);
  visit(FieldInfo{"evaluation_episodes", "--eval-episodes", "evaluation episodes each time, of one fixed set",
                  FieldCheck::kPositive},
        c.evaluation_episodes);
  visit(FieldInfo{"upright_index", nullptr, "torso_upright's index in the observation (-1: none)"},
        c.upright_index);
  visit(FieldInfo{"exploration_correlation", nullptr,
                  "AR(1) correlation of the exploration noise, [0, 1) (0: white)", FieldCheck::kUnitOpen},
        c.exploration_correlation);
  visit(FieldInfo{"action_repeat", nullptr,
                  "env steps each action is held for, one transition per action (1: every step)",
                  FieldCheck::kPositive},
        c.action_repeat);
}

// Every field: mpo's, then the agent's own.
template <typename Config, typename Visitor>
void forEachAgentField(Config& c, Visitor&& visit) {
  forEachMpoField(c.mpo, visit);
  forEachAgentOwnField(c, visit);
}

// The same as ROS parameters ("  ~name   help (default)"): the learner node's --help.
std::string fieldParameterUsage(const AgentConfig& config);

// The usage lines of the table's options ("  --flag N   help (default)"), defaults from config.
std::string fieldUsage(const AgentConfig& config);

}  // namespace quadruped_mpo
