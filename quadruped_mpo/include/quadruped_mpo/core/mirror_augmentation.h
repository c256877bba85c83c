// The paper's change to MPO (its Algorithm 1) as one optional extension: with it enabled, every
// learner step also learns from the mirror image of its data. The critic is fitted on
// (M_s s_t, M_a a_t) with the same TD targets; the M-step sees the mirrored states M_s s'_j with
// the mirrored samples M_a a_ij and the same E-step weights q_ij (the target-critic evaluations
// are shared, not repeated); its KL terms are taken at the mirrored states as well. Disabled, each
// call hands its input through unchanged, so the learner has no branches of its own.
#pragma once

#include <Eigen/Core>

#include <optional>

#include "quadruped_mpo/core/gaussian_policy.h"
#include "quadruped_mpo/core/mpo_mirror.h"
#include "quadruped_symmetry/signed_permutation.h"

namespace quadruped_mpo {

// Throws std::invalid_argument unless the mirror has these sizes.
void requireMirrorSizes(const MpoMirror& mirror, int observation_size, int action_size);

class MirrorAugmentation {
 public:
  // Disabled: the identity.
  MirrorAugmentation() = default;
  // Enabled needs a mirror of the given sizes (std::invalid_argument otherwise).
  MirrorAugmentation(bool enabled, std::optional<MpoMirror> mirror, int observation_size, int action_size);

  bool enabled() const { return enabled_; }
  // Copies of each sample the learner trains on: 2 enabled, 1 disabled.
  int copies() const { return enabled_ ? 2 : 1; }
  const std::optional<MpoMirror>& mirror() const { return mirror_; }

  // The M-step's states: [s' | M_s s'] (enabled) or s'.
  void policyStates(Eigen::MatrixXf& out, const Eigen::MatrixXf& states) const;

  // The critic's batch: observations [s | M_s s], actions [a | M_a a], targets [y | y].
  void criticBatch(Eigen::MatrixXf& observations_out, Eigen::MatrixXf& actions_out, Eigen::VectorXf& targets_out,
                   const Eigen::MatrixXf& observations, const Eigen::MatrixXf& actions,
                   const Eigen::VectorXf& targets) const;

  // The M-step's samples (A x N*B, state-major) and weights (N x B): [a | M_a a] and [q | q],
  // matching the columns of policyStates.
  void policySamples(Eigen::MatrixXf& actions_out, Eigen::MatrixXf& weights_out, const Eigen::MatrixXf& actions,
                     const Eigen::MatrixXf& weights) const;

 private:
  bool enabled_ = false;
  std::optional<MpoMirror> mirror_;
};

// out = [in | P in]: in's columns followed by their images under P (out must not be in).
void appendMirroredColumns(Eigen::MatrixXf& out, const Eigen::MatrixXf& in,
                           const quadruped_symmetry::SignedPermutation& permutation);

// The policy's asymmetry E_j || mu(M_s s_j) - M_a mu(s_j) || over the columns of observations:
// zero for a policy that commutes with the mirror. ws is scratch.
float policyMirrorError(const GaussianPolicy<float>& policy, GaussianPolicy<float>::Workspace& ws,
                        const MpoMirror& mirror, const Eigen::MatrixXf& observations);

}  // namespace quadruped_mpo
