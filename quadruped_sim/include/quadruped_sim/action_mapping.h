// How an action reaches the actuators: clipped to each actuator's control range as it is (the
// control suite's raw action spec), or in the canonical space of every entry in [-1, 1], mapped
// affinely onto each actuator's range (Acme's canonical action spec, which its MPO learns in).
#pragma once

namespace quadruped_sim {

enum class ActionSpace {
  kRaw,        // ctrl = clip(a, lo, hi): lift spans [-1, 1.1] and extend [-0.8, 0.8]
  kCanonical,  // ctrl = lo + (clip(a, -1, 1) + 1) / 2 * (hi - lo): [-1, 1] covers every range
};

// Parses "raw" or "canonical"; throws std::invalid_argument naming the bad value.
ActionSpace parseActionSpace(const char* name);
const char* toString(ActionSpace space);

// The control an actuator with range [lo, hi] receives for action entry a.
double actionToControl(ActionSpace space, double a, double lo, double hi);

}  // namespace quadruped_sim
