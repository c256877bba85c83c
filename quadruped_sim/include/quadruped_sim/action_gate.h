// Decides whether an action that arrives over ROS may drive the simulation: the right size,
// finite, and answering the step the sim published (lockstep) or a recent one (paced). ROS-free,
// so that the sim node stays thin and this logic has its own unit test.
#pragma once

#include <cstdint>
#include <string>

namespace quadruped_sim {

// lockstep: one environment step per action answering the latest step; paced: fixed real-time
// rate, the latest valid action held.
enum class SimMode { kLockstep, kPaced };

// Parses "lockstep" or "paced"; throws std::invalid_argument naming the bad value.
SimMode parseSimMode(const std::string& name);
const char* toString(SimMode mode);

// What was wrong with a refused action.
enum class Refusal {
  kNone,          // accepted
  kWrongSize,     // not action_size values
  kNotFinite,     // a NaN or infinite entry
  kStale,         // answers an older step, another episode, or a step already answered
  kNotPublished,  // answers a step the sim has not published (yet)
  kDriven,        // a command while Actions drive the sim (a learner's data would not be what was applied)
};

const char* toString(Refusal refusal);

struct GateVerdict {
  Refusal refusal = Refusal::kNone;
  std::string reason;  // names the problem and the values involved; empty when accepted
  bool accepted() const { return refusal == Refusal::kNone; }
};

// Refusals since construction, by kind (they add up to total).
struct RefusalCounts {
  uint64_t total = 0;
  uint64_t wrong_size = 0;
  uint64_t not_finite = 0;
  uint64_t stale = 0;
  uint64_t not_published = 0;
  uint64_t driven = 0;
  std::string last_reason;
};

class ActionGate {
 public:
  // Throws std::invalid_argument for a non-positive action_size.
  ActionGate(SimMode mode, int action_size);

  // The sim published this step: from now on actions must answer it (lockstep) or a step of
  // its episode no older than the last accepted one (paced).
  void published(uint64_t episode_id, uint32_t step_index);

  // Checks an action that says it answers (episode_id, step_index); counts a refusal. An
  // accepted lockstep action marks its step answered, so a duplicate is refused as stale.
  GateVerdict check(uint64_t episode_id, uint32_t step_index, const double* action, int size);

  // Checks only size and finiteness (the step service answers the latest step by definition);
  // counts a refusal.
  GateVerdict checkValues(const double* action, int size);

  // A command (no step id, by hand): checked as checkValues, and refused (kDriven) while Actions
  // drive the sim: the last answer it took was an Action and action_publishers says a node still
  // publishes them (a learner, a policy player). A command then would be applied in place of the
  // driver's action while the driver goes on as if its own had been. Counts a refusal.
  GateVerdict checkCommand(const double* action, int size, bool action_publishers);

  // The last answer accepted was an Action (check), not a command or a step call.
  bool drivenByActions() const { return last_answer_action_; }

  const RefusalCounts& counts() const { return counts_; }
  SimMode mode() const { return mode_; }
  int actionSize() const { return action_size_; }

 private:
  GateVerdict valuesVerdict(const double* action, int size) const;
  GateVerdict stepVerdict(uint64_t episode_id, uint32_t step_index) const;
  GateVerdict count(GateVerdict verdict);

  SimMode mode_;
  int action_size_;
  bool has_step_ = false;
  uint64_t episode_id_ = 0;
  uint32_t step_index_ = 0;
  bool answered_ = false;           // lockstep: the latest step already has its action
  bool has_accepted_ = false;       // paced: an action of this episode was accepted
  uint32_t accepted_step_ = 0;      // paced: the step the held action answers
  bool last_answer_action_ = false; // the last accepted answer was an Action
  RefusalCounts counts_;
};

}  // namespace quadruped_sim
