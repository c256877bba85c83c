#include "quadruped_sim/move_reward.h"

namespace quadruped_sim {

double uprightReward(double torso_upright) {
  // A rotation matrix entry is in [-1, 1], but the one MuJoCo computes can be an ulp outside it
  // (the fuzzer's bf9f59d2: -1 - 1e-16 gave a reward of -5.6e-17); NaN has no upright at all.
  if (!(torso_upright > -1.0)) return 0.0;
  if (torso_upright >= 1.0) return 1.0;
  return (1.0 + torso_upright) / 2.0;
}

double forwardReward(double forward_velocity, double desired_speed) {
  // The control suite's tolerance: bounds [v*, inf), margin v*, value 0.5 at the margin, linear.
  if (forward_velocity >= desired_speed) return 1.0;
  if (!(forward_velocity > -desired_speed)) return 0.0;  // NaN too
  return 0.5 + 0.5 * forward_velocity / desired_speed;
}

double moveReward(double torso_upright, double forward_velocity, double desired_speed) {
  return uprightReward(torso_upright) * forwardReward(forward_velocity, desired_speed);
}

}  // namespace quadruped_sim
