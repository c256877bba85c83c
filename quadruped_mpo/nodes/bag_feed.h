// Recorded training data (a bag of record.launch: a sim's bundled steps and the learner's actions)
// fed to an Agent the way the learner node feeds it live: the same StepStream decides which steps
// reach the agent, each step's recorded answer becomes the action taken (Agent::setTakenAction),
// and a step the sim reached with another action than that answer stores no transition, as live
// (applied_action.h), so the same transitions give the same replay content. No master, no sim.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "quadruped_mpo/agent/agent.h"

namespace quadruped_mpo_node {

struct BagFeedCounts {
  std::uint64_t steps_read = 0;       // EnvSteps on the step topic
  std::uint64_t actions_read = 0;     // Actions on the action topic
  std::uint64_t steps_fed = 0;        // handed to the agent
  std::uint64_t stale_steps = 0;      // duplicates and leftovers (StepStream)
  std::uint64_t broken_episodes = 0;  // a gap, or a sim restart: cut where the gap is
  std::uint64_t unanswered_starts = 0;  // first steps nobody answered (the sim's own before a reset)
  std::uint64_t missing_actions = 0;  // a later step whose answer is not in the bag: its episode cut there
  std::uint64_t refused_steps = 0;    // the agent refused them (bad size, NaN): that episode cut
  std::uint64_t episodes_ended = 0;   // last steps fed
  std::uint64_t foreign_steps = 0;    // fed, but reached by another action than the recorded answer: no transition
};

// Reads step_topic and action_topic of the bag at path in recording order and feeds agent; after
// each last step calls after_episode, which returns false to stop there (a budget). Throws
// std::runtime_error naming the bag when it cannot be opened or holds no step on step_topic.
BagFeedCounts feedBag(const std::string& path, const std::string& step_topic, const std::string& action_topic,
                      quadruped_mpo::Agent* agent, const std::function<bool()>& after_episode);

}  // namespace quadruped_mpo_node
