// Detecting a simulation that has gone bad, so that an episode ends instead of handing out NaN.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

namespace quadruped_sim {

// Zeroes the warning counters that signal instability, so that checkDivergence sees only new ones.
void clearInstabilityWarnings(mjData* d);

// Empty if the state is healthy; otherwise what went wrong (for a message): a MuJoCo instability warning (bad qpos,
// qvel or qacc, which also makes MuJoCo reset the state; contact or constraint buffer full) or a
// non-finite qpos, qvel or act entry.
std::string checkDivergence(const mjModel* m, const mjData* d);

// True if all n values are finite.
bool allFinite(const double* values, int n);

}  // namespace quadruped_sim
