// The critic Q(s, a): an Mlp on concat(observation, clip(action, -1, 1)) with one linear output,
// or, categorical (critic_atoms >= 2, categorical_critic.h), N logits over a fixed support whose
// expected value is Q.
#pragma once

#include <optional>
#include <vector>

#include "quadruped_mpo/core/categorical_critic.h"
#include "quadruped_mpo/core/mlp.h"
#include "quadruped_mpo/core/mpo_mirror.h"
#include "quadruped_mpo/core/observation_normalizer.h"

namespace quadruped_mpo {

template <typename S>
class Critic {
 public:
  struct Workspace {
    typename Mlp<S>::Workspace net;
    MatrixX<S> input;              // concat(observation, clipped action), kept for backward
    MatrixX<S> observation_part;   // forwardSampled: W0_obs s + b0 per state
    // Symmetrised (setMirror): [s | M_s s], [a | M_a a], the averaged Q and the network's gradient.
    MatrixX<S> observations, actions, q, grad_net_q;
    MatrixX<S> normalized;  // forwardSampled under a normaliser: the normalised observations
    MatrixX<S> probabilities, values;  // values(): the softmax of the logits and its expectation
  };

  Critic() = default;
  // hidden_layer_norm: a LayerNorm in every hidden layer (Mlp), not only the first.
  // support: categorical with support.atoms >= 2 outputs (logits), scalar by default.
  Critic(int observation_size, int action_size, std::vector<int> hidden_sizes, bool hidden_layer_norm = false,
         CategoricalSupport support = {});

  Mlp<S>& network() { return network_; }
  const Mlp<S>& network() const { return network_; }
  int observationSize() const { return observation_size_; }
  int actionSize() const { return action_size_; }
  const CategoricalSupport& support() const { return support_; }
  // Rows of forward's output: support.atoms (logits) when categorical, else 1 (Q).
  int outputs() const { return network_.outputSize(); }

  // With a mirror, Q is the network symmetrised about it (equivariant_networks.h):
  // (q(s, a) + q(M_s s, M_a a)) / 2, at twice the cost. nullopt: the network's own q. A categorical
  // critic averages its logits so (its distribution is softmax of the mean logits: a distribution,
  // and mirror-invariant, with backward unchanged).
  void setMirror(std::optional<MpoMirror> mirror) { mirror_ = std::move(mirror); }
  const std::optional<MpoMirror>& mirror() const { return mirror_; }

  // The network sees normalizer's image of the observation part of its input, never of the
  // action (observation_normalization); the identity by default.
  void setObservationNormalizer(ObservationNormalizer normalizer) { normalizer_ = std::move(normalizer); }
  const ObservationNormalizer& observationNormalizer() const { return normalizer_; }

  // Q(s_j, clip(a_j)) for every column j: 1 x B (categorical: the logits, outputs() x B).
  const MatrixX<S>& forward(Workspace& ws, const ConstMatrixRef<S>& observations,
                            const ConstMatrixRef<S>& actions) const;

  // Q(s_j, clip(a_ij)) for samples_per_state actions per state, actions laid out state-major
  // (column j * N + i): 1 x N*B (categorical: the logits, outputs() x N*B). The observation's share of the first layer is computed once per
  // state instead of once per sample. Not for backward.
  const MatrixX<S>& forwardSampled(Workspace& ws, const ConstMatrixRef<S>& observations,
                                   const ConstMatrixRef<S>& actions, int samples_per_state) const;

  // Q(s_j, clip(a_j)) as a value, 1 x B: forward's own output, or the categorical critic's
  // expected value sum_k softmax(logits)_k z_k. Not for backward.
  const MatrixX<S>& values(Workspace& ws, const ConstMatrixRef<S>& observations, const ConstMatrixRef<S>& actions) const;

  // Back-propagates d loss / d output (outputs() x B) of the last forward(ws, ...) into grad_parameters.
  void backward(VectorRef<S> grad_parameters, Workspace& ws, const ConstMatrixRef<S>& grad_q) const;

 private:
  // The network's own q (the plain passes).
  const MatrixX<S>& networkForward(Workspace& ws, const ConstMatrixRef<S>& observations,
                                   const ConstMatrixRef<S>& actions) const;
  const MatrixX<S>& networkForwardSampled(Workspace& ws, const ConstMatrixRef<S>& observations,
                                          const ConstMatrixRef<S>& actions, int samples_per_state) const;

  Mlp<S> network_;
  std::optional<MpoMirror> mirror_;
  ObservationNormalizer normalizer_;
  CategoricalSupport support_;
  int observation_size_ = 0;
  int action_size_ = 0;
};

extern template class Critic<float>;
extern template class Critic<double>;

}  // namespace quadruped_mpo
