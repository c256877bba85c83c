#include "quadruped_sim/sim_clock.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace quadruped_sim {

SimClock::SimClock(double control_timestep) : control_timestep_(control_timestep) {
  if (!(std::isfinite(control_timestep) && control_timestep > 0.0)) {
    throw std::invalid_argument("SimClock: control_timestep " + std::to_string(control_timestep) +
                                " is not positive");
  }
}

void SimClock::beginEpisode(double episode_start_time) {
  const double first = any_ ? last_ + control_timestep_ : 0.0;
  offset_ = first - episode_start_time;
}

double SimClock::stamp(double episode_time) {
  const double t = offset_ + episode_time;
  if (any_ && t < last_) {
    throw std::logic_error("SimClock: stamp " + std::to_string(t) + " s is before the last one " +
                           std::to_string(last_) + " s (episode time " + std::to_string(episode_time) + " s)");
  }
  last_ = t;
  any_ = true;
  return t;
}

double SimClock::idle(double seconds) {
  if (!(std::isfinite(seconds) && seconds > 0.0)) {
    throw std::invalid_argument("SimClock: idle time " + std::to_string(seconds) + " s is not positive");
  }
  if (!any_) throw std::logic_error("SimClock: idle before the first stamp");
  offset_ += seconds;
  last_ += seconds;
  return last_;
}

}  // namespace quadruped_sim
