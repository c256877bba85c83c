#include "quadruped_mpo/core/gaussian_policy.h"

#include <cmath>

#include "quadruped_mpo/core/equivariant_networks.h"
#include "quadruped_mpo/core/layers.h"

namespace quadruped_mpo {

template <typename S>
GaussianPolicy<S>::GaussianPolicy(int observation_size, std::vector<int> hidden_sizes, int action_size,
                                  S init_stddev, S min_stddev)
    : network_(observation_size, std::move(hidden_sizes), 2 * action_size),
      action_size_(action_size),
      stddev_scale_(init_stddev / softplus<S>(S(0))),
      min_stddev_(min_stddev) {}

template <typename S>
void GaussianPolicy<S>::forward(Workspace& ws, const ConstMatrixRef<S>& observations) const {
  if (!mirror_) {
    networkForward(ws, observations, ws.mean, ws.stddev);
    return;
  }
  // One pass of the network over [s | M_s s], then each half averaged with the other's mirror.
  appendMirrored<S>(ws.input, observations, mirror_->observation);
  networkForward(ws, ws.input, ws.net_mean, ws.net_stddev);
  averageWithMirror<S>(ws.mean, ws.net_mean, mirror_->action, true);
  averageWithMirror<S>(ws.stddev, ws.net_stddev, mirror_->action, false);
}

template <typename S>
void GaussianPolicy<S>::backward(VectorRef<S> grad_parameters, Workspace& ws, const ConstMatrixRef<S>& observations,
                                 const ConstMatrixRef<S>& grad_mean, const ConstMatrixRef<S>& grad_stddev) const {
  if (!mirror_) {
    networkBackward(grad_parameters, ws, observations, grad_mean, grad_stddev);
    return;
  }
  averageWithMirrorBackward<S>(ws.grad_net_mean, grad_mean, mirror_->action, true);
  averageWithMirrorBackward<S>(ws.grad_net_stddev, grad_stddev, mirror_->action, false);
  networkBackward(grad_parameters, ws, ws.input, ws.grad_net_mean, ws.grad_net_stddev);
}

template <typename S>
void GaussianPolicy<S>::networkForward(Workspace& ws, const ConstMatrixRef<S>& observations, MatrixX<S>& mean,
                                       MatrixX<S>& stddev) const {
  // Under a normaliser the network runs on the normalised observations (backward reuses them).
  if (!normalizer_.isIdentity()) normalizer_.apply<S>(observations, ws.normalized);
  const MatrixX<S>& out =
      normalizer_.isIdentity() ? network_.forward(ws.net, observations) : network_.forward(ws.net, ws.normalized);
  mean = out.topRows(action_size_);
  stddev.resize(action_size_, out.cols());
  // The bottom half of the output is the stddev pre-activation.
  for (Eigen::Index c = 0; c < out.cols(); ++c) {
    for (int d = 0; d < action_size_; ++d) {
      stddev(d, c) = softplus<S>(out(action_size_ + d, c)) * stddev_scale_ + min_stddev_;
    }
  }
}

template <typename S>
void GaussianPolicy<S>::networkBackward(VectorRef<S> grad_parameters, Workspace& ws,
                                        const ConstMatrixRef<S>& observations, const ConstMatrixRef<S>& grad_mean,
                                        const ConstMatrixRef<S>& grad_stddev) const {
  const MatrixX<S>& out = ws.net.outputs.back();
  ws.grad_output.resize(2 * action_size_, out.cols());
  ws.grad_output.topRows(action_size_) = grad_mean;
  // d stddev / d x = sigmoid(x) * scale.
  for (Eigen::Index c = 0; c < out.cols(); ++c) {
    for (int d = 0; d < action_size_; ++d) {
      ws.grad_output(action_size_ + d, c) = grad_stddev(d, c) * sigmoid<S>(out(action_size_ + d, c)) * stddev_scale_;
    }
  }
  if (normalizer_.isIdentity()) {
    network_.backward(grad_parameters, nullptr, ws.net, observations, ws.grad_output);
  } else {
    network_.backward(grad_parameters, nullptr, ws.net, ws.normalized, ws.grad_output);
  }
}

template class GaussianPolicy<float>;
template class GaussianPolicy<double>;

}  // namespace quadruped_mpo
