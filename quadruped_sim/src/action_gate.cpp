#include "quadruped_sim/action_gate.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadruped_sim {

SimMode parseSimMode(const std::string& name) {
  if (name == "lockstep") return SimMode::kLockstep;
  if (name == "paced") return SimMode::kPaced;
  throw std::invalid_argument("mode '" + name + "' is not one of lockstep, paced");
}

const char* toString(SimMode mode) { return mode == SimMode::kLockstep ? "lockstep" : "paced"; }

const char* toString(Refusal refusal) {
  switch (refusal) {
    case Refusal::kNone: return "none";
    case Refusal::kWrongSize: return "wrong_size";
    case Refusal::kNotFinite: return "not_finite";
    case Refusal::kStale: return "stale";
    case Refusal::kNotPublished: return "not_published";
    case Refusal::kDriven: return "driven";
  }
  return "unknown";
}

ActionGate::ActionGate(SimMode mode, int action_size) : mode_(mode), action_size_(action_size) {
  if (action_size <= 0) {
    throw std::invalid_argument("ActionGate: action_size " + std::to_string(action_size) + " is not positive");
  }
}

void ActionGate::published(uint64_t episode_id, uint32_t step_index) {
  // A new episode forgets the held action's step; a new step of the same episode is unanswered.
  if (!has_step_ || episode_id != episode_id_) has_accepted_ = false;
  has_step_ = true;
  episode_id_ = episode_id;
  step_index_ = step_index;
  answered_ = false;
}

GateVerdict ActionGate::check(uint64_t episode_id, uint32_t step_index, const double* action, int size) {
  // Values first: a malformed action is reported as such even when it is also late.
  GateVerdict verdict = valuesVerdict(action, size);
  if (verdict.accepted()) verdict = stepVerdict(episode_id, step_index);
  if (!verdict.accepted()) return count(verdict);
  // Remember what the accepted action answered, to refuse duplicates (lockstep) and reordering (paced).
  answered_ = true;
  has_accepted_ = true;
  accepted_step_ = step_index;
  last_answer_action_ = true;
  return verdict;
}

GateVerdict ActionGate::checkValues(const double* action, int size) {
  GateVerdict verdict = valuesVerdict(action, size);
  if (!verdict.accepted()) return count(verdict);
  answered_ = true;
  last_answer_action_ = false;
  return verdict;
}

GateVerdict ActionGate::checkCommand(const double* action, int size, bool action_publishers) {
  GateVerdict verdict = valuesVerdict(action, size);
  if (verdict.accepted() && last_answer_action_ && action_publishers) {
    verdict.refusal = Refusal::kDriven;
    verdict.reason = "a command while Actions drive this sim (a learner or player answers its steps): it would be "
                     "applied in place of the driver's action; commands drive a sim that no node answers by Action";
  }
  if (!verdict.accepted()) return count(verdict);
  answered_ = true;
  last_answer_action_ = false;
  return verdict;
}

GateVerdict ActionGate::valuesVerdict(const double* action, int size) const {
  GateVerdict verdict;
  if (size != action_size_ || (size > 0 && action == nullptr)) {
    verdict.refusal = Refusal::kWrongSize;
    verdict.reason = "action has " + std::to_string(size) + " values, expected " + std::to_string(action_size_);
    return verdict;
  }
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(action[i])) {
      std::ostringstream reason;
      reason << "action[" << i << "] is " << action[i] << " (every entry must be finite)";
      verdict.refusal = Refusal::kNotFinite;
      verdict.reason = reason.str();
      return verdict;
    }
  }
  return verdict;
}

GateVerdict ActionGate::stepVerdict(uint64_t episode_id, uint32_t step_index) const {
  GateVerdict verdict;
  std::ostringstream reason;
  reason << "action answers episode " << episode_id << " step " << step_index;
  // Nothing to answer before the first step.
  if (!has_step_) {
    verdict.refusal = Refusal::kNotPublished;
    reason << ", but no step has been published yet";
    verdict.reason = reason.str();
    return verdict;
  }
  const auto latest = [&] { reason << " (latest step: episode " << episode_id_ << " step " << step_index_ << ")"; };
  // An episode the sim has not reached, or a step beyond the latest one.
  if (episode_id > episode_id_ || (episode_id == episode_id_ && step_index > step_index_)) {
    verdict.refusal = Refusal::kNotPublished;
    reason << ", which has not been published";
    latest();
  } else if (episode_id < episode_id_) {
    verdict.refusal = Refusal::kStale;
    reason << ", an episode that is over";
    latest();
  } else if (mode_ == SimMode::kLockstep && step_index < step_index_) {
    verdict.refusal = Refusal::kStale;
    reason << ", an old step";
    latest();
  } else if (mode_ == SimMode::kLockstep && answered_) {
    verdict.refusal = Refusal::kStale;
    reason << ", which was already answered";
  } else if (mode_ == SimMode::kPaced && has_accepted_ && step_index < accepted_step_) {
    verdict.refusal = Refusal::kStale;
    reason << ", older than the held action's step " << accepted_step_;
  }
  if (!verdict.accepted()) verdict.reason = reason.str();
  return verdict;
}

GateVerdict ActionGate::count(GateVerdict verdict) {
  ++counts_.total;
  switch (verdict.refusal) {
    case Refusal::kWrongSize: ++counts_.wrong_size; break;
    case Refusal::kNotFinite: ++counts_.not_finite; break;
    case Refusal::kStale: ++counts_.stale; break;
    case Refusal::kNotPublished: ++counts_.not_published; break;
    case Refusal::kDriven: ++counts_.driven; break;
    case Refusal::kNone: break;
  }
  counts_.last_reason = verdict.reason;
  return verdict;
}

}  // namespace quadruped_sim
