#include "quadruped_sim/seed_sequence.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace quadruped_sim {
namespace {

constexpr uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
using quadruped_common::splitmix64;

}  // namespace

SeededActions::SeededActions(uint64_t seed, int size, double low, double high)
    : state_(splitmix64(seed)), size_(size), low_(low), high_(high) {
  if (size <= 0) throw std::invalid_argument("SeededActions: size " + std::to_string(size) + " is not positive");
  if (!(std::isfinite(low) && std::isfinite(high) && low < high)) {
    throw std::invalid_argument("SeededActions: range [" + std::to_string(low) + ", " + std::to_string(high) +
                                ") is empty or not finite");
  }
}

void SeededActions::next(double* out) {
  for (int i = 0; i < size_; ++i) {
    // splitmix64 stream; the top 53 bits make a double uniform in [0, 1).
    state_ += kGolden;
    const double unit = static_cast<double>(splitmix64(state_) >> 11) * 0x1.0p-53;
    out[i] = low_ + (high_ - low_) * unit;
  }
}

std::vector<double> SeededActions::next() {
  std::vector<double> action(size_);
  next(action.data());
  return action;
}

}  // namespace quadruped_sim
