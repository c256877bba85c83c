// The learner node's parameters, ros_controllers style: every hyper-parameter of the agent (the
// MPO config's fields by their own names, the schedule's too) is a private parameter with the
// reference default, read by one generic reader per field type, and every value taken is logged.
#pragma once

#include <ros/ros.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "quadruped_mpo/agent_config.h"

namespace quadruped_mpo_node {

// Calls visit(name, &field) for every hyper-parameter of config that is read as it is stored
// (the MPO config's fields, then the agent's ratio and evaluation interval). The schedule and the
// condition are read from ~mode and ~condition by readAgentConfig.
template <typename Visitor>
void forEachAgentField(quadruped_mpo::AgentConfig* config, Visitor&& visit) {
  quadruped_mpo::MpoConfig& m = config->mpo;
  visit("observation_dim", &m.observation_dim);
  visit("action_dim", &m.action_dim);
  visit("policy_layers", &m.policy_layers);
  visit("critic_layers", &m.critic_layers);
  visit("init_scale", &m.init_scale);
  visit("output_init_scale", &m.output_init_scale);
  visit("init_stddev", &m.init_stddev);
  visit("min_stddev", &m.min_stddev);
  visit("num_samples", &m.num_samples);
  visit("epsilon", &m.epsilon);
  visit("epsilon_mean", &m.epsilon_mean);
  visit("divide_epsilon_mean_by_action_dim", &m.divide_epsilon_mean_by_action_dim);
  visit("epsilon_stddev", &m.epsilon_stddev);
  visit("action_penalization", &m.action_penalization);
  visit("epsilon_penalty", &m.epsilon_penalty);
  visit("init_log_temperature", &m.init_log_temperature);
  visit("init_log_alpha_mean", &m.init_log_alpha_mean);
  visit("init_log_alpha_stddev", &m.init_log_alpha_stddev);
  visit("dual_floor", &m.dual_floor);
  visit("policy_learning_rate", &m.policy_learning_rate);
  visit("critic_learning_rate", &m.critic_learning_rate);
  visit("dual_learning_rate", &m.dual_learning_rate);
  visit("adam_beta1", &m.adam_beta1);
  visit("adam_beta2", &m.adam_beta2);
  visit("adam_epsilon", &m.adam_epsilon);
  visit("max_gradient_norm", &m.max_gradient_norm);
  visit("target_update_period", &m.target_update_period);
  visit("batch_size", &m.batch_size);
  visit("discount", &m.discount);
  visit("n_step", &m.n_step);
  visit("replay_size", &m.replay_size);
  visit("min_replay_size", &m.min_replay_size);
  visit("samples_per_insert", &m.samples_per_insert);
  visit("seed", &m.seed);
  visit("learner_steps_per_env_step", &config->learner_steps_per_env_step);
  visit("evaluation_interval", &config->evaluation_interval);
  visit("evaluation_episodes", &config->evaluation_episodes);
  visit("exploration_correlation", &config->exploration_correlation);
  visit("upright_index", &config->upright_index);
}

// Reads a private parameter that holds the default on entry and the value taken on return, and
// logs "<node>: param ~name = value". A parameter set with the wrong type (a list for a number, a
// float for an integer, a negative seed) throws std::invalid_argument naming it and what it
// holds, instead of silently keeping the default. Floats accept integers ("1" for 1.0);
// a string list also accepts one comma-separated string ("sim0,sim1").
class ParamReader {
 public:
  ParamReader(const ros::NodeHandle& pnh, std::string node) : pnh_(pnh), node_(std::move(node)) {}

  void read(const std::string& name, int* value);
  void read(const std::string& name, double* value);
  void read(const std::string& name, float* value);
  void read(const std::string& name, bool* value);
  void read(const std::string& name, std::uint64_t* value);
  void read(const std::string& name, std::string* value);
  void read(const std::string& name, std::vector<int>* value);
  void read(const std::string& name, std::vector<std::string>* value);

  // Names read so far.
  const std::set<std::string>& known() const { return known_; }
  // The private parameters that are set but that nothing read (typos such as ~bach_size).
  std::vector<std::string> unknown() const;

 private:
  // The parameter's value when set; false when unset.
  bool fetch(const std::string& name, XmlRpc::XmlRpcValue* value);
  [[noreturn]] void wrongType(const std::string& name, XmlRpc::XmlRpcValue& value, const char* expected) const;
  void log(const std::string& name, const std::string& text) const;

  ros::NodeHandle pnh_;
  std::string node_;
  std::set<std::string> known_;
};

// The agent's config from the private parameters of pnh: ~preset (default | paper) gives the values
// the others start from, then every field of forEachAgentField, then
// ~condition (normal | augmented: mpo.augmentation) and ~mode (lockstep | free: the schedule).
// Validated: std::invalid_argument names the first bad parameter and its value.
quadruped_mpo::AgentConfig readAgentConfig(ParamReader* reader);

}  // namespace quadruped_mpo_node
