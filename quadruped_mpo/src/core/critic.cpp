#include "quadruped_mpo/core/critic.h"

#include <stdexcept>
#include <string>
#include <type_traits>

#include "quadruped_mpo/core/equivariant_networks.h"
#include "quadruped_mpo/core/product_precision.h"

namespace quadruped_mpo {

namespace {

// out += a * b through the float32 kernel float32_onednn or float32_mixed gives it
// (product_precision.h): the first layer's two parts of the sampled forward. Not bfloat16's: that
// precision leaves them in float32.
template <typename S>
bool sampledFirstLayerProduct(MatrixX<S>& out, const ConstMatrixRef<S>& a, const ConstMatrixRef<S>& b) {
  if constexpr (std::is_same_v<S, float>) {
    return float32KernelProduct(out, a, false, b, false, true);
  } else {
    (void)out, (void)a, (void)b;
    return false;
  }
}

// Both inputs must describe the same states (std::invalid_argument otherwise).
void requireShapes(const char* what, Eigen::Index obs_rows, Eigen::Index act_rows, int obs_size, int act_size,
                   Eigen::Index obs_cols, Eigen::Index act_cols, int samples) {
  if (obs_rows != obs_size || act_rows != act_size || act_cols != obs_cols * samples) {
    throw std::invalid_argument(std::string(what) + ": observations " + std::to_string(obs_rows) + "x" +
                                std::to_string(obs_cols) + " and actions " + std::to_string(act_rows) + "x" +
                                std::to_string(act_cols) + " do not fit " + std::to_string(obs_size) + " / " +
                                std::to_string(act_size) + " with " + std::to_string(samples) + " per state");
  }
}

}  // namespace

template <typename S>
Critic<S>::Critic(int observation_size, int action_size, std::vector<int> hidden_sizes, bool hidden_layer_norm,
                  CategoricalSupport support)
    : network_(observation_size + action_size, std::move(hidden_sizes), support.categorical() ? support.atoms : 1,
               hidden_layer_norm),
      support_(support),
      observation_size_(observation_size),
      action_size_(action_size) {}

template <typename S>
const MatrixX<S>& Critic<S>::forward(Workspace& ws, const ConstMatrixRef<S>& observations,
                                     const ConstMatrixRef<S>& actions) const {
  if (!mirror_) return networkForward(ws, observations, actions);
  requireShapes("Critic::forward", observations.rows(), actions.rows(), observation_size_, action_size_,
                observations.cols(), actions.cols(), 1);
  // One pass over [s | M_s s], [a | M_a a] (clip commutes with the signed permutation), then the
  // two halves averaged.
  appendMirrored<S>(ws.observations, observations, mirror_->observation);
  appendMirrored<S>(ws.actions, actions, mirror_->action);
  const MatrixX<S>& q = networkForward(ws, ws.observations, ws.actions);
  const Eigen::Index b = observations.cols();
  ws.q = S(0.5) * (q.leftCols(b) + q.rightCols(b));
  return ws.q;
}

template <typename S>
const MatrixX<S>& Critic<S>::forwardSampled(Workspace& ws, const ConstMatrixRef<S>& observations,
                                            const ConstMatrixRef<S>& actions, int samples_per_state) const {
  if (!mirror_) return networkForwardSampled(ws, observations, actions, samples_per_state);
  requireShapes("Critic::forwardSampled", observations.rows(), actions.rows(), observation_size_, action_size_,
                observations.cols(), actions.cols(), samples_per_state);
  // State-major: the mirrored state B + j owns columns (B + j) N + i, the image of column j N + i,
  // so the mirrored half of the output lines up with the original one column for column.
  appendMirrored<S>(ws.observations, observations, mirror_->observation);
  appendMirrored<S>(ws.actions, actions, mirror_->action);
  const MatrixX<S>& q = networkForwardSampled(ws, ws.observations, ws.actions, samples_per_state);
  const Eigen::Index columns = actions.cols();
  ws.q = S(0.5) * (q.leftCols(columns) + q.rightCols(columns));
  return ws.q;
}

template <typename S>
const MatrixX<S>& Critic<S>::values(Workspace& ws, const ConstMatrixRef<S>& observations,
                                    const ConstMatrixRef<S>& actions) const {
  const MatrixX<S>& out = forward(ws, observations, actions);
  if (!support_.categorical()) return out;
  softmaxColumns<S>(ws.probabilities, out);
  expectedValues<S>(ws.values, ws.probabilities, support_);
  return ws.values;
}

template <typename S>
void Critic<S>::backward(VectorRef<S> grad_parameters, Workspace& ws, const ConstMatrixRef<S>& grad_q) const {
  if (!mirror_) {
    network_.backward(grad_parameters, nullptr, ws.net, ws.input, grad_q);
    return;
  }
  const Eigen::Index b = grad_q.cols();
  ws.grad_net_q.resize(grad_q.rows(), 2 * b);
  ws.grad_net_q.leftCols(b) = S(0.5) * grad_q;
  ws.grad_net_q.rightCols(b) = S(0.5) * grad_q;
  network_.backward(grad_parameters, nullptr, ws.net, ws.input, ws.grad_net_q);
}

template <typename S>
const MatrixX<S>& Critic<S>::networkForward(Workspace& ws, const ConstMatrixRef<S>& observations,
                                            const ConstMatrixRef<S>& actions) const {
  requireShapes("Critic::forward", observations.rows(), actions.rows(), observation_size_, action_size_,
                observations.cols(), actions.cols(), 1);
  ws.input.resize(observation_size_ + action_size_, observations.cols());
  if (normalizer_.isIdentity()) {
    ws.input.topRows(observation_size_) = observations;
  } else {
    normalizer_.apply<S>(observations, ws.input.topRows(observation_size_));
  }
  ws.input.bottomRows(action_size_) = actions.array().max(S(-1)).min(S(1));
  return network_.forward(ws.net, ws.input);
}

template <typename S>
const MatrixX<S>& Critic<S>::networkForwardSampled(Workspace& ws, const ConstMatrixRef<S>& observations,
                                                   const ConstMatrixRef<S>& actions, int samples_per_state) const {
  requireShapes("Critic::forwardSampled", observations.rows(), actions.rows(), observation_size_, action_size_,
                observations.cols(), actions.cols(), samples_per_state);
  const auto w0 = network_.weight(network_.parameters(), 0);
  // W0 [s; a] + b0 = (W0_obs s + b0) + W0_act clip(a): the first term once per state, written
  // into each of its samples' columns, the second accumulated onto it.
  ws.observation_part.resize(w0.rows(), observations.cols());
  ws.observation_part.colwise() = network_.bias(network_.parameters(), 0);
  if (!normalizer_.isIdentity()) normalizer_.apply<S>(observations, ws.normalized);
  const ConstMatrixRef<S> states = normalizer_.isIdentity() ? observations : ConstMatrixRef<S>(ws.normalized);
  if (!sampledFirstLayerProduct<S>(ws.observation_part, w0.leftCols(observation_size_), states)) {
    ws.observation_part.noalias() += w0.leftCols(observation_size_) * states;
  }
  ws.input.resize(action_size_, actions.cols());
  ws.input = actions.array().max(S(-1)).min(S(1));
  ws.net.outputs.resize(network_.numLinear());
  MatrixX<S>& pre = ws.net.outputs[0];
  pre.resize(w0.rows(), actions.cols());
  for (Eigen::Index j = 0; j < observations.cols(); ++j) {
    pre.middleCols(j * samples_per_state, samples_per_state).colwise() = ws.observation_part.col(j);
  }
  if (!sampledFirstLayerProduct<S>(pre, w0.rightCols(action_size_), ws.input)) pre.noalias() += w0.rightCols(action_size_) * ws.input;
  return network_.forwardFromFirstPreactivation(ws.net);
}

template class Critic<float>;
template class Critic<double>;

}  // namespace quadruped_mpo
