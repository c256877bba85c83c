// lockstep_driver's private parameters: the config with its defaults, the table that names each
// one once (read, --help, checks: quadruped_common/param_table.h), and the help text. ROS-free.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "quadruped_common/node_help.h"
#include "quadruped_common/param_table.h"

namespace quadruped_sim {

// Every private parameter of the driver, with its default (forEachLockstepDriverParam says what
// each means).
struct LockstepDriverConfig {
  int seed = 0;
  int steps = 0;
  double action_low = -1.0;
  double action_high = 1.0;
  int wait_for_subscribers = 1;
  double max_rate = 0.0;
  bool shutdown_when_done = true;

  // Throws std::invalid_argument naming the first bad parameter and its value.
  void validate() const;
};

// The table: each parameter's name, meaning and own check, in --help's order.
template <typename Config, typename Visitor>
void forEachLockstepDriverParam(Config& c, Visitor&& visit) {
  using quadruped_common::ParamCheck;
  using quadruped_common::ParamInfo;
  visit(ParamInfo{"seed", "seed of the action sequence (>= 0)", ParamCheck::kNonNegative}, c.seed);
  visit(ParamInfo{"steps", "steps to answer, then stop (0: no limit)", ParamCheck::kNonNegative}, c.steps);
  visit(ParamInfo{"action_low", "actions are uniform in [action_low, action_high)", ParamCheck::kFinite},
        c.action_low);
  visit(ParamInfo{"action_high", "(the sim clips them to the control ranges)", ParamCheck::kFinite}, c.action_high);
  visit(ParamInfo{"wait_for_subscribers", "answer only once this many listen to action (the sim, and a recorder: 2)",
                  ParamCheck::kPositive},
        c.wait_for_subscribers);
  visit(ParamInfo{"max_rate",
                  "answers per second at most (0: no limit; a recorder's queue holds 100 messages, so\n"
                  "      recording wants a few hundred at most)",
                  ParamCheck::kNonNegative},
        c.max_rate);
  visit(ParamInfo{"shutdown_when_done", "leave the graph after ~steps answers"}, c.shutdown_when_done);
}

inline void LockstepDriverConfig::validate() const {
  forEachLockstepDriverParam(*this, quadruped_common::ParamChecker());
  if (!(action_low < action_high)) {
    throw std::invalid_argument("parameter ~action_low = " + quadruped_common::paramText(action_low) +
                                ", ~action_high = " + quadruped_common::paramText(action_high) + " is not a range");
  }
}

// --help: what the driver does, then the table with the defaults.
inline std::string lockstepDriverHelp() {
  quadruped_common::NodeHelp help(
      "quadruped_sim", "lockstep_driver",
      "Answers every step of a lockstep sim (topic step) with the next action of a seeded uniform\n"
      "sequence on topic action, as fast as the sim answers (benchmarks, recordings, demos).");
  const LockstepDriverConfig defaults;
  forEachLockstepDriverParam(defaults, help);
  return help.note("A bad value (wrong type, negative, an empty range) ends the node at start-up naming the parameter.")
      .text();
}

}  // namespace quadruped_sim
