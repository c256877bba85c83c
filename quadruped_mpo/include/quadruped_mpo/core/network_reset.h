// Periodic resets of the networks' last layers (Nikishin et al. 2022, "The primacy bias in deep
// RL"): every reset_period gradient steps the learner draws the last reset_layers linear layers of
// its online policy and critic afresh, with the initialisation of construction, and forgets their
// Adam moments, so that networks fitted to the early replay can keep learning at high update
// ratios. The target networks are not reset (MpoLearner::update says why).
#pragma once

#include <cstdint>
#include <random>

#include "quadruped_mpo/core/adam.h"
#include "quadruped_mpo/core/mlp.h"

namespace quadruped_mpo {

// Whether the step taken from step count steps_before is followed by a reset: steps_before a
// positive multiple of period. Never for period 0 (nothing is drawn then).
inline bool resetFollowsStep(std::int64_t steps_before, int period) {
  return period > 0 && steps_before > 0 && steps_before % period == 0;
}

// The Adam moments of parameters [first, end) set to 0. The step count is the vector's, shared
// with the parameters kept: the reset ones start again from zero moments under its bias correction.
void zeroAdamMomentsFrom(AdamState& adam, Eigen::Index first);

// The last `layers` linear layers of network reinitialised from rng (Mlp::reinitializeLastLayers)
// and their Adam moments in adam zeroed; the other layers and their moments are left as they are.
void resetLastLayers(Mlp<float>& network, AdamState& adam, std::mt19937_64& rng, int layers, float hidden_scale,
                     float output_scale);

}  // namespace quadruped_mpo
