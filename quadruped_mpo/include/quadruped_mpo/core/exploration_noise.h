// The behaviour policy's noise: a = mu(s) + sigma(s) * e_t with e_t of unit variance per entry,
// either white (Acme's MPO: a fresh normal draw each step) or temporally correlated, an AR(1)
// process e_t = c e_{t-1} + sqrt(1 - c^2) xi_t (xi_t standard normal), restarted each episode.
// Why: the quadruped's actuators low-pass their controls (a 0.1 s filter at 50 Hz control), so a
// white draw of stddev 0.7 moves an activation by about 0.2, too little to ever roll the robot off
// its back (0 of 45 back starts under white noise; several under noise held for 10 steps). The
// correlated noise keeps each step's marginal distribution N(mu, sigma^2), which the learner's
// samples come from, and only changes which actions follow which in the replay.
#pragma once

#include <Eigen/Core>

#include <random>

namespace quadruped_mpo {

class ExplorationNoise {
 public:
  // correlation c in [0, 1): 0 is white noise (every draw independent).
  ExplorationNoise(int dim, float correlation);

  // Forgets the previous draw: the next one is a fresh standard normal (an episode's start).
  void restart() { started_ = false; }

  // The next e_t from rng: for c = 0 exactly the standard normals fillStandardNormal draws.
  const Eigen::VectorXf& next(std::mt19937_64& rng);

 private:
  float correlation_;
  bool started_ = false;
  Eigen::MatrixXf draw_;  // dim x 1
  Eigen::VectorXf state_;
};

}  // namespace quadruped_mpo
