#include "quadruped_sim/action_mapping.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace quadruped_sim {

ActionSpace parseActionSpace(const char* name) {
  const std::string text = name == nullptr ? "" : name;
  if (text == "raw") return ActionSpace::kRaw;
  if (text == "canonical") return ActionSpace::kCanonical;
  throw std::invalid_argument("unknown action space '" + text + "' (expected 'canonical' or 'raw')");
}

const char* toString(ActionSpace space) { return space == ActionSpace::kCanonical ? "canonical" : "raw"; }

double actionToControl(ActionSpace space, double a, double lo, double hi) {
  if (space == ActionSpace::kRaw) return std::min(std::max(a, lo), hi);
  // The midpoint plus the half-range times a: a symmetric range maps -a onto -ctrl exactly, which
  // the sagittal mirror's sign flips rely on.
  const double clipped = std::min(std::max(a, -1.0), 1.0);
  return 0.5 * (lo + hi) + 0.5 * (hi - lo) * clipped;
}

}  // namespace quadruped_sim
