// Simulation time for ROS stamps and /clock: each episode's MuJoCo time restarts at its reset,
// so episodes are laid end to end with a monotonic offset and the published time never goes
// backwards (tf, rosbag and use_sim_time nodes rely on that).
#pragma once

namespace quadruped_sim {

class SimClock {
 public:
  // control_timestep: the gap put between an episode's last stamp and the next one's first.
  // Throws std::invalid_argument unless it is positive and finite.
  explicit SimClock(double control_timestep);

  // An episode starts whose MuJoCo time is now episode_start_time: its first stamp comes one
  // control step after the last stamp given out (0 for the very first episode).
  void beginEpisode(double episode_start_time);

  // The stamp (seconds) of the current episode's MuJoCo time episode_time. Throws
  // std::logic_error when it would be earlier than the last stamp (time went backwards).
  double stamp(double episode_time);

  // The sim stands still for seconds (a lockstep sim waiting for its action, a paused one): the
  // clock moves on by that much and returns the new stamp, and the episode's later stamps follow
  // it (each step still 20 ms after the one before, plus the time stood still). So a node can
  // republish an unchanged state with fresh stamps (tf refuses a repeated one) without sending
  // time backwards. Throws std::invalid_argument unless seconds is positive and finite, and
  // std::logic_error before any stamp (nothing to hold).
  double idle(double seconds);

  // The last stamp given out (0 before any).
  double last() const { return last_; }

 private:
  double control_timestep_;
  double offset_ = 0.0;
  double last_ = 0.0;
  bool any_ = false;
};

}  // namespace quadruped_sim
