// The policy: an Mlp whose 2 * action_size outputs are the mean (linear, as Acme's
// MultivariateNormalDiagHead for the control suite; the environment clips) and the stddev
// pre-activation of a diagonal Gaussian, stddev = softplus(x) * init_stddev / softplus(0) + min_stddev.
#pragma once

#include <optional>
#include <vector>

#include "quadruped_mpo/core/mlp.h"
#include "quadruped_mpo/core/mpo_mirror.h"
#include "quadruped_mpo/core/observation_normalizer.h"

namespace quadruped_mpo {

template <typename S>
class GaussianPolicy {
 public:
  struct Workspace {
    typename Mlp<S>::Workspace net;
    MatrixX<S> mean;         // action_size x B
    MatrixX<S> stddev;       // action_size x B
    MatrixX<S> grad_output;  // backward scratch
    // Symmetrised (setMirror): the network's pass at [s | M_s s] and its gradients.
    MatrixX<S> input, net_mean, net_stddev, grad_net_mean, grad_net_stddev;
    MatrixX<S> normalized;  // the network's input under a normaliser, kept for backward
  };

  GaussianPolicy() = default;
  GaussianPolicy(int observation_size, std::vector<int> hidden_sizes, int action_size, S init_stddev, S min_stddev);

  Mlp<S>& network() { return network_; }
  const Mlp<S>& network() const { return network_; }
  int observationSize() const { return network_.inputSize(); }
  int actionSize() const { return action_size_; }

  // With a mirror, the policy is the network symmetrised about it (equivariant_networks.h):
  // mean (f(s) + M_a f(M_s s)) / 2, stddev (g(s) + |M_a| g(M_s s)) / 2, at twice the cost.
  // nullopt: the network's own mean and stddev. The parameters are the network's either way.
  void setMirror(std::optional<MpoMirror> mirror) { mirror_ = std::move(mirror); }
  const std::optional<MpoMirror>& mirror() const { return mirror_; }

  // The network sees normalizer's image of every observation (observation_normalization);
  // the identity by default. Inside the symmetrisation: s and M_s s are normalised each.
  void setObservationNormalizer(ObservationNormalizer normalizer) { normalizer_ = std::move(normalizer); }
  const ObservationNormalizer& observationNormalizer() const { return normalizer_; }

  // Mean and stddev of the policy at every column of observations, into ws.mean and ws.stddev.
  void forward(Workspace& ws, const ConstMatrixRef<S>& observations) const;

  // Back-propagates d loss / d mean and d loss / d stddev of the last forward(ws, observations)
  // into grad_parameters (accumulated, laid out like network().parameters()).
  void backward(VectorRef<S> grad_parameters, Workspace& ws, const ConstMatrixRef<S>& observations,
                const ConstMatrixRef<S>& grad_mean, const ConstMatrixRef<S>& grad_stddev) const;

 private:
  // The network's own mean and stddev at observations.
  void networkForward(Workspace& ws, const ConstMatrixRef<S>& observations, MatrixX<S>& mean,
                      MatrixX<S>& stddev) const;
  void networkBackward(VectorRef<S> grad_parameters, Workspace& ws, const ConstMatrixRef<S>& observations,
                       const ConstMatrixRef<S>& grad_mean, const ConstMatrixRef<S>& grad_stddev) const;

  Mlp<S> network_;
  std::optional<MpoMirror> mirror_;
  ObservationNormalizer normalizer_;
  int action_size_ = 0;
  S stddev_scale_ = S(1);  // init_stddev / softplus(0)
  S min_stddev_ = S(0);
};

extern template class GaussianPolicy<float>;
extern template class GaussianPolicy<double>;

}  // namespace quadruped_mpo
