// A trained policy measured on the Move environment in-process: a run's checkpoint loaded with the
// config of its settings (settings.yaml, which every driver writes), then episodes of
// the mean policy from given reset seeds, with what `evaluate` and `gait_symmetry` report:
//   - the returns, the righting rate of the back starts and the upright starts' mean return, as an
//     evaluation block counts them (training_statistics.h);
//   - the policy mirror error E_t ||mu(M_s s_t) - M_a mu(s_t)|| over the visited states;
//   - two left/right symmetry indices of the joint torques (qfrc_actuator at the hinges), over the
//     mirrored joint pairs (j, j') with mirror sign sigma:
//       instantaneous  SI_t = sum_t sum_pairs |tau_j(t) - sigma tau_j'(t)|
//                             / sum_t sum_pairs (|tau_j(t)| + |tau_j'(t)|) / 2
//         0 when the legs mirror each other at every instant (pronk/bound-like), larger for a
//         gait whose sides alternate, even a perfectly symmetric walk half a cycle apart;
//       Robinson      SI_R = sum_pairs |A_j - A_j'| / sum_pairs (A_j + A_j') / 2,  A_j = mean_t |tau_j(t)|
//         phase-free: 0 when each joint works as hard as its mirror counterpart.
//     Both are in [0, 2]; 0 is perfectly symmetric.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/experiment/experiment.h"
#include "quadruped_mpo/core/gaussian_policy.h"
#include "quadruped_mpo/experiment/policy_file.h"
#include "quadruped_symmetry/sagittal_mirror.h"

namespace quadruped_mpo {

// A trained policy with the config it was trained with and the model's mirror (derived once:
// evaluatePolicy needs its joint pairs too): from a run's checkpoint (agent holds the whole agent
// then) or from a policy file (policy_file.h; agent is null, the config is what the file says).
struct LoadedRun {
  ExperimentConfig config;
  quadruped_symmetry::SagittalMirror mirror;
  GaussianPolicy<float> policy;
  std::int64_t environment_steps = 0, gradient_steps = 0;
  std::unique_ptr<Agent> agent;
};

// Loads a run's checkpoint with the config of the run directory holding it (readRunSettings:
// its settings.yaml; then the checkpoint's own settings), or a policy file (told apart by its magic). task and episode_steps
// override the saved ones when given (a learner node's run does not know its sim's). Throws
// std::runtime_error naming the file that is missing or does not fit this model: a policy file
// whose observation or action layout, action ranges or mirror differ from the Move environment's.
LoadedRun loadRun(const std::string& path, std::optional<quadruped_sim::Task> task = std::nullopt,
                  std::optional<int> episode_steps = std::nullopt);

// The policy file of a loaded run: its network, the Move environment's names, ranges and mirror.
PolicyFile policyFileOf(const LoadedRun& run);

struct PolicyEvaluation {
  std::vector<double> returns;         // one per episode
  double mean_return = 0;
  double righting_rate = 0;            // NaN without back starts
  double upright_return = 0;           // NaN without upright starts
  double policy_mirror_error = 0;
  double torque_symmetry_instantaneous = 0;
  double torque_symmetry_robinson = 0;
  std::vector<std::string> pairs;      // the mirrored hinge pairs compared ("a<->b")
  std::int64_t steps = 0;
  // The critic's value Q(s, mu(s)) of the visited states by torso_upright: on the back (below
  // -0.5), on the side (-0.5 to 0.5), upright (above 0.5); NaN where none was visited or the run
  // has no critic (a policy file) or no upright index. What the critic expects from each posture.
  double q_back = 0, q_side = 0, q_upright = 0;
  std::int64_t states_back = 0, states_side = 0, states_upright = 0;
  // The policy at the same visited states, by the same postures (NaN where none was visited or the
  // run has no upright index): its mean stddev over action dimensions, and the share of action
  // dimensions whose mean lies outside [-1, 1], where the environment clips it. A mean beyond the
  // clip with a small stddev explores nothing: every sample is clipped to the same action.
  double stddev_back = 0, stddev_side = 0, stddev_upright = 0;
  double beyond_clip_back = 0, beyond_clip_side = 0, beyond_clip_upright = 0;
};

// Episodes of run's mean policy on a Move environment of its config, one per seed.
PolicyEvaluation evaluatePolicy(const LoadedRun& run, const std::vector<std::uint64_t>& seeds);

// The first `episodes` start states of the fixed evaluation set (Agent::evaluationSeed), the ones
// every training run's evaluation blocks use.
std::vector<std::uint64_t> evaluationSetSeeds(int episodes);

}  // namespace quadruped_mpo
