#include "quadruped_sim/move_reward.h"

namespace quadruped_sim {

double uprightReward(double torso_upright) { return (1.0 + torso_upright) / 2.0; }

double forwardReward(double forward_velocity, double desired_speed) {
  // The control suite's tolerance: bounds [v*, inf), margin v*, value 0.5 at the margin, linear.
  if (forward_velocity >= desired_speed) return 1.0;
  if (forward_velocity <= -desired_speed) return 0.0;
  return 0.5 + 0.5 * forward_velocity / desired_speed;
}

double moveReward(double torso_upright, double forward_velocity, double desired_speed) {
  return uprightReward(torso_upright) * forwardReward(forward_velocity, desired_speed);
}

}  // namespace quadruped_sim
