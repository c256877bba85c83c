// The mirror_loss condition as one extension (Yu, Turk and Liu 2018, "Learning Symmetric and
// Low-Energy Locomotion"; rsl_rl's symmetry extension offers it beside data augmentation): the
// M-step's policy loss gains the penalty
//   weight * mean_j || mu(M_s s_j) - M_a mu(s_j) ||^2
// over its states s_j, the policy mean's distance from commuting with the mirror. Its gradient flows
// through both terms (the penalty as written; rsl_rl holds the mirrored target fixed instead), and
// it is clipped with the rest of the policy gradient. The stddev is not penalised, as in the paper.
// Disabled, the one call (accumulate) returns 0 and touches nothing.
#pragma once

#include <optional>

#include "quadruped_mpo/core/eigen_types.h"
#include "quadruped_mpo/core/gaussian_policy.h"
#include "quadruped_mpo/core/mpo_mirror.h"

namespace quadruped_mpo {

// The penalty on two batches of means and its gradients: mirrored_mean = mu(M_s s) (A x B), mean
// = mu(s). grad_mean += d / d mean; grad_mirrored_mean = d / d mirrored_mean (resized).
template <typename S>
S mirrorLoss(MatrixX<S>& grad_mean, MatrixX<S>& grad_mirrored_mean, const MatrixX<S>& mean,
             const MatrixX<S>& mirrored_mean, const quadruped_symmetry::SignedPermutation& action, S weight);

class MirrorLoss {
 public:
  template <typename S>
  struct Workspace {
    MatrixX<S> states;                // M_s s
    typename GaussianPolicy<S>::Workspace policy;  // the pass at M_s s
    MatrixX<S> grad_mirrored_mean, grad_stddev;
  };

  // Disabled.
  MirrorLoss() = default;
  // Enabled needs a mirror of the given sizes (std::invalid_argument otherwise); weight >= 0 is
  // checked by MpoConfig::validate.
  MirrorLoss(bool enabled, float weight, const std::optional<MpoMirror>& mirror, int observation_size,
             int action_size);

  bool enabled() const { return enabled_; }
  float weight() const { return weight_; }

  // Adds the penalty at the columns of states to a policy gradient in the making: mean is the
  // policy's mean there (the M-step's forward pass), grad_mean that pass's gradient, to which
  // d penalty / d mean is added before its backward; the mirrored pass is run and back-propagated
  // here into grad_parameters. Returns the penalty (0 disabled).
  template <typename S>
  S accumulate(VectorRef<S> grad_parameters, MatrixX<S>& grad_mean, Workspace<S>& ws, const GaussianPolicy<S>& policy,
               const MatrixX<S>& states, const MatrixX<S>& mean) const;

 private:
  bool enabled_ = false;
  float weight_ = 0;
  std::optional<MpoMirror> mirror_;
};

}  // namespace quadruped_mpo
