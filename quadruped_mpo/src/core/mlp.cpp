#include "quadruped_mpo/core/mlp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "quadruped_mpo/core/layers.h"

namespace quadruped_mpo {

template <typename S>
Mlp<S>::Mlp(int input_size, std::vector<int> hidden_sizes, int output_size, bool hidden_layer_norm)
    : input_size_(input_size), output_size_(output_size), hidden_sizes_(std::move(hidden_sizes)),
      hidden_layer_norm_(hidden_layer_norm) {
  // Sizes are checked here as well as in MpoConfig: networks are also built alone (tests).
  if (input_size_ <= 0 || output_size_ <= 0 || hidden_sizes_.empty()) {
    throw std::invalid_argument("Mlp: input size " + std::to_string(input_size_) + ", output size " +
                                std::to_string(output_size_) + " and " + std::to_string(hidden_sizes_.size()) +
                                " hidden layers; all must be positive");
  }
  for (int size : hidden_sizes_) {
    if (size <= 0) throw std::invalid_argument("Mlp: hidden layer size " + std::to_string(size) + " must be > 0");
  }
  // Flat layout: W0 b0 gain offset, then W b per further layer (and, with hidden_layer_norm, the
  // gain and offset of each further hidden layer after its b).
  Eigen::Index at = 0;
  hidden_gain_offset_.assign(numLinear(), 0);
  hidden_offset_offset_.assign(numLinear(), 0);
  for (int l = 0; l < numLinear(); ++l) {
    weight_offset_.push_back(at);
    at += static_cast<Eigen::Index>(rowsOf(l)) * colsOf(l);
    bias_offset_.push_back(at);
    at += rowsOf(l);
    if (l == 0) {
      gain_offset_ = at;
      at += hidden_sizes_[0];
      offset_offset_ = at;
      at += hidden_sizes_[0];
    } else if (hidden_layer_norm_ && l < numLinear() - 1) {
      hidden_gain_offset_[l] = at;
      at += rowsOf(l);
      hidden_offset_offset_[l] = at;
      at += rowsOf(l);
    }
  }
  num_parameters_ = at;
  parameters_ = VectorX<S>::Zero(num_parameters_);
  setGainsToOne();
}

template <typename S>
void Mlp<S>::setGainsToOne(int first) {
  if (first == 0) gain(parameters_).setOnes();
  for (int l = std::max(first, 1); hidden_layer_norm_ && l < numLinear() - 1; ++l) {
    parameters_.segment(hidden_gain_offset_[l], rowsOf(l)).setOnes();
  }
}

template <typename S>
void Mlp<S>::initialize(std::mt19937_64& rng, S hidden_scale, S output_scale) {
  reinitializeLastLayers(rng, numLinear(), hidden_scale, output_scale);
}

template <typename S>
void Mlp<S>::reinitializeLastLayers(std::mt19937_64& rng, int layers, S hidden_scale, S output_scale) {
  if (layers < 1 || layers > numLinear()) {
    throw std::invalid_argument("Mlp::reinitializeLastLayers: " + std::to_string(layers) + " layers of " +
                                std::to_string(numLinear()) + ", expected 1 to " + std::to_string(numLinear()));
  }
  // The layers' parameters are the tail of the flat vector: biases and offsets 0, gains 1, then
  // the weights drawn layer by layer, column-major.
  const int first = numLinear() - layers;
  parameters_.tail(num_parameters_ - layerOffset(first)).setZero();
  setGainsToOne(first);
  for (int l = first; l < numLinear(); ++l) {
    const bool output = l == numLinear() - 1;
    // Uniform on [-limit, limit] has variance limit^2 / 3.
    const double variance = output ? double(output_scale) / colsOf(l) : double(hidden_scale) / rowsOf(l);
    const double limit = std::sqrt(3.0 * variance);
    auto w = weight(parameters_, l);
    for (Eigen::Index c = 0; c < w.cols(); ++c) {
      for (Eigen::Index r = 0; r < w.rows(); ++r) w(r, c) = static_cast<S>(limit * (2.0 * uniform01(rng) - 1.0));
    }
  }
}

template <typename S>
Eigen::Map<MatrixX<S>> Mlp<S>::weight(VectorX<S>& flat, int l) const {
  return Eigen::Map<MatrixX<S>>(flat.data() + weight_offset_[l], rowsOf(l), colsOf(l));
}
template <typename S>
Eigen::Map<const MatrixX<S>> Mlp<S>::weight(const VectorX<S>& flat, int l) const {
  return Eigen::Map<const MatrixX<S>>(flat.data() + weight_offset_[l], rowsOf(l), colsOf(l));
}
template <typename S>
Eigen::Map<VectorX<S>> Mlp<S>::bias(VectorX<S>& flat, int l) const {
  return Eigen::Map<VectorX<S>>(flat.data() + bias_offset_[l], rowsOf(l));
}
template <typename S>
Eigen::Map<const VectorX<S>> Mlp<S>::bias(const VectorX<S>& flat, int l) const {
  return Eigen::Map<const VectorX<S>>(flat.data() + bias_offset_[l], rowsOf(l));
}
template <typename S>
Eigen::Map<VectorX<S>> Mlp<S>::gain(VectorX<S>& flat) const {
  return Eigen::Map<VectorX<S>>(flat.data() + gain_offset_, hidden_sizes_[0]);
}
template <typename S>
Eigen::Map<const VectorX<S>> Mlp<S>::gain(const VectorX<S>& flat) const {
  return Eigen::Map<const VectorX<S>>(flat.data() + gain_offset_, hidden_sizes_[0]);
}
template <typename S>
Eigen::Map<VectorX<S>> Mlp<S>::offset(VectorX<S>& flat) const {
  return Eigen::Map<VectorX<S>>(flat.data() + offset_offset_, hidden_sizes_[0]);
}
template <typename S>
Eigen::Map<const VectorX<S>> Mlp<S>::offset(const VectorX<S>& flat) const {
  return Eigen::Map<const VectorX<S>>(flat.data() + offset_offset_, hidden_sizes_[0]);
}

template <typename S>
const MatrixX<S>& Mlp<S>::forward(Workspace& ws, const ConstMatrixRef<S>& input) const {
  if (input.rows() != input_size_) {
    throw std::invalid_argument("Mlp::forward: input has " + std::to_string(input.rows()) + " rows, expected " +
                                std::to_string(input_size_));
  }
  ws.outputs.resize(numLinear());
  linearForward<S>(ws.outputs[0], weight(parameters_, 0), bias(parameters_, 0), input);
  return forwardFromFirstPreactivation(ws);
}

template <typename S>
const MatrixX<S>& Mlp<S>::forwardFromFirstPreactivation(Workspace& ws) const {
  ws.outputs.resize(numLinear());
  // First layer: LayerNorm then tanh, in place over the pre-activation.
  MatrixX<S>& first = ws.outputs[0];
  layerNormTanhForward<S>(first, ws.normalized, ws.inv_stddev, gain(parameters_), offset(parameters_), first);
  // Further hidden layers: Linear (then LayerNorm) then ELU, in place; the output layer is linear.
  if (hidden_layer_norm_) {
    ws.hidden_normalized.resize(numLinear());
    ws.hidden_inv_stddev.resize(numLinear());
  }
  for (int l = 1; l < numLinear(); ++l) {
    linearForward<S>(ws.outputs[l], weight(parameters_, l), bias(parameters_, l), ws.outputs[l - 1]);
    if (l == numLinear() - 1) break;
    if (hidden_layer_norm_) {
      layerNormForward<S>(ws.outputs[l], ws.hidden_normalized[l], ws.hidden_inv_stddev[l],
                          parameters_.segment(hidden_gain_offset_[l], rowsOf(l)),
                          parameters_.segment(hidden_offset_offset_[l], rowsOf(l)), ws.outputs[l]);
    }
    eluForward<S>(ws.outputs[l], ws.outputs[l]);
  }
  return ws.outputs.back();
}

template <typename S>
void Mlp<S>::backward(VectorRef<S> grad_parameters, MatrixX<S>* grad_input, Workspace& ws,
                      const ConstMatrixRef<S>& input, const ConstMatrixRef<S>& grad_output) const {
  if (grad_parameters.size() != num_parameters_) {
    throw std::invalid_argument("Mlp::backward: gradient has " + std::to_string(grad_parameters.size()) +
                                " entries, expected " + std::to_string(num_parameters_));
  }
  // Maps over the caller's gradient storage, laid out like parameters().
  auto grad_weight = [&](int l) {
    return Eigen::Map<MatrixX<S>>(grad_parameters.data() + weight_offset_[l], rowsOf(l), colsOf(l));
  };
  auto grad_bias = [&](int l) { return Eigen::Map<VectorX<S>>(grad_parameters.data() + bias_offset_[l], rowsOf(l)); };
  const int last = numLinear() - 1;
  // One gradient buffer per layer output, so that repeated calls never reallocate.
  ws.grads.resize(numLinear());
  // Output layer, then the ELU layers from the top down; grads[l] is d loss / d outputs[l].
  ws.grads[last] = grad_output;
  for (int l = last; l >= 1; --l) {
    if (l < last) eluBackward<S>(ws.grads[l], ws.grads[l], ws.outputs[l]);
    if (l < last && hidden_layer_norm_) {
      Eigen::Map<VectorX<S>> grad_gain(grad_parameters.data() + hidden_gain_offset_[l], rowsOf(l));
      Eigen::Map<VectorX<S>> grad_offset(grad_parameters.data() + hidden_offset_offset_[l], rowsOf(l));
      layerNormBackward<S>(ws.grad_pre, grad_gain, grad_offset, ws.grads[l], ws.hidden_normalized[l],
                           ws.hidden_inv_stddev[l], parameters_.segment(hidden_gain_offset_[l], rowsOf(l)));
      ws.grads[l].swap(ws.grad_pre);
    }
    linearBackward<S>(grad_weight(l), grad_bias(l), &ws.grads[l - 1], weight(parameters_, l), ws.outputs[l - 1],
                      ws.grads[l]);
  }
  // First layer: tanh, LayerNorm, Linear.
  tanhBackward<S>(ws.grads[0], ws.grads[0], ws.outputs[0]);
  Eigen::Map<VectorX<S>> grad_gain(grad_parameters.data() + gain_offset_, hidden_sizes_[0]);
  Eigen::Map<VectorX<S>> grad_offset(grad_parameters.data() + offset_offset_, hidden_sizes_[0]);
  layerNormBackward<S>(ws.grad_pre, grad_gain, grad_offset, ws.grads[0], ws.normalized, ws.inv_stddev,
                       gain(parameters_));
  linearBackward<S>(grad_weight(0), grad_bias(0), grad_input, weight(parameters_, 0), input, ws.grad_pre);
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace quadruped_mpo
