// The Move task's reward, a free function so that it can be tested at its boundaries.
#pragma once

namespace quadruped_sim {

// Each term, and so the reward, is in [0, 1] for any input: a value outside the term's domain is
// clamped to it, NaN earns 0. (A diverged step earns 0 too: MoveEnv::step.)

// (1 + torso_upright) / 2: 1 upright, 0.5 on its side, 0 upside down.
double uprightReward(double torso_upright);

// 1 for v >= v*, 0.5 + 0.5 v / v* in between, 0 for v <= -v* (the control suite's linear tolerance).
double forwardReward(double forward_velocity, double desired_speed);

// upright * move, in [0, 1]; torso_upright is the world z of the torso z axis, forward_velocity the
// velocimeter x (torso frame), desired_speed v* (0.5 walk, 5 run).
double moveReward(double torso_upright, double forward_velocity, double desired_speed);

}  // namespace quadruped_sim
