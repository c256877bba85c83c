// The equivariant condition as one extension: networks symmetric about the sagittal mirror by
// construction instead of by data or by a penalty. The policy's mean and stddev are
//   mu(s) = (f(s) + M_a f(M_s s)) / 2,   stddev(s) = (g(s) + |M_a| g(M_s s)) / 2
// (f, g the network's own; |M_a| permutes without the signs: a stddev has none), so that
// mu(M_s s) = M_a mu(s) and stddev(M_s s) = |M_a| stddev(s) exactly; the critic is
//   Q(s, a) = (q(s, a) + q(M_s s, M_a a)) / 2,
// invariant under the mirror. The symmetrisation lives in the networks (GaussianPolicy::setMirror,
// Critic::setMirror), so every user of a policy — the learner's M-step and targets, acting, the
// agent's actor copy, gait_symmetry, the mirror error — sees the same symmetric function, and the
// parameters, checkpoints and target copies stay those of one plain network. The learner's one call
// point is makeEquivariant at construction, before the targets are copied from the online networks.
#pragma once

#include <optional>

#include "quadruped_mpo/core/critic.h"
#include "quadruped_mpo/core/eigen_types.h"
#include "quadruped_mpo/core/gaussian_policy.h"
#include "quadruped_mpo/core/mpo_mirror.h"

namespace quadruped_mpo {

// Enabled: symmetrises policy and critic about mirror (std::invalid_argument without one, or for
// one of the wrong sizes). Disabled: leaves them as they are.
void makeEquivariant(bool enabled, const std::optional<MpoMirror>& mirror, GaussianPolicy<float>& policy,
                     Critic<float>& critic);

// The helpers of the symmetrised passes (any scalar: float in the learner, double in the tests).
// out = [in | P in]: in's columns followed by their images under P (out must not be in).
template <typename S>
void appendMirrored(MatrixX<S>& out, const ConstMatrixRef<S>& in, const quadruped_symmetry::SignedPermutation& p);
// out = (in.leftCols(B) + P in.rightCols(B)) / 2 with B = in.cols() / 2; signed_map false uses |P|.
template <typename S>
void averageWithMirror(MatrixX<S>& out, const MatrixX<S>& in, const quadruped_symmetry::SignedPermutation& p,
                       bool signed_map);
// The adjoint of averageWithMirror: grad_in = [grad_out / 2 | P^T grad_out / 2].
template <typename S>
void averageWithMirrorBackward(MatrixX<S>& grad_in, const ConstMatrixRef<S>& grad_out,
                               const quadruped_symmetry::SignedPermutation& p, bool signed_map);

}  // namespace quadruped_mpo
