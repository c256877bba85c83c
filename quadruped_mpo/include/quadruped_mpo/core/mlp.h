// The MLP of the reference (Acme's LayerNormMLP plus a linear output): Linear -> LayerNorm -> tanh,
// then Linear -> ELU per further hidden layer (Linear -> LayerNorm -> ELU with hidden_layer_norm,
// as the critics of SimBa and BRO normalise every layer), then a linear output layer. All
// parameters live in one flat vector (Adam, clipping, target copies and checkpoints work on it as
// a whole); layers are views into it.
#pragma once

#include <random>
#include <vector>

#include "quadruped_mpo/core/eigen_types.h"

namespace quadruped_mpo {

template <typename S>
class Mlp {
 public:
  // Activations of one forward pass, kept for the backward pass; reused between calls.
  struct Workspace {
    std::vector<MatrixX<S>> outputs;  // per layer: hidden activations, the last one the network output
    MatrixX<S> normalized;            // LayerNorm's normalized input of the first layer
    VectorX<S> inv_stddev;            // LayerNorm's 1/stddev per column
    std::vector<MatrixX<S>> grads;    // backward: d loss / d outputs[l]
    MatrixX<S> grad_pre;              // backward: d loss / d first pre-activation
    // hidden_layer_norm: LayerNorm's normalized input and 1/stddev of hidden layer l >= 1.
    std::vector<MatrixX<S>> hidden_normalized;
    std::vector<VectorX<S>> hidden_inv_stddev;
  };

  Mlp() = default;
  // hidden_sizes must not be empty; every size > 0 (std::invalid_argument). hidden_layer_norm: a
  // LayerNorm (gain and offset of its own) before the ELU of every hidden layer after the first.
  Mlp(int input_size, std::vector<int> hidden_sizes, int output_size, bool hidden_layer_norm = false);

  // Hidden weights uniform with variance hidden_scale / fan_out, output weights uniform with
  // variance output_scale / fan_in, biases 0, LayerNorm gain 1 and offset 0.
  void initialize(std::mt19937_64& rng, S hidden_scale, S output_scale);
  // The same for the last `layers` linear layers only (their LayerNorms included), drawn in
  // initialize()'s order; the earlier layers are left as they are. 1 <= layers <= numLinear()
  // (std::invalid_argument). initialize() is reinitializeLastLayers(rng, numLinear(), ...).
  void reinitializeLastLayers(std::mt19937_64& rng, int layers, S hidden_scale, S output_scale);

  int inputSize() const { return input_size_; }
  int outputSize() const { return output_size_; }
  const std::vector<int>& hiddenSizes() const { return hidden_sizes_; }
  bool hiddenLayerNorm() const { return hidden_layer_norm_; }
  // Linear layers, the output layer included.
  int numLinear() const { return static_cast<int>(hidden_sizes_.size()) + 1; }
  Eigen::Index numParameters() const { return num_parameters_; }
  // Where linear layer l's parameters begin in the flat vector: layers l, l + 1, ... (with their
  // LayerNorms) fill it from there to the end.
  Eigen::Index layerOffset(int l) const { return weight_offset_[l]; }

  VectorX<S>& parameters() { return parameters_; }
  const VectorX<S>& parameters() const { return parameters_; }

  // Views of layer l's pieces inside a flat vector laid out like parameters() (the parameters
  // themselves or a gradient).
  Eigen::Map<MatrixX<S>> weight(VectorX<S>& flat, int l) const;
  Eigen::Map<const MatrixX<S>> weight(const VectorX<S>& flat, int l) const;
  Eigen::Map<VectorX<S>> bias(VectorX<S>& flat, int l) const;
  Eigen::Map<const VectorX<S>> bias(const VectorX<S>& flat, int l) const;
  Eigen::Map<VectorX<S>> gain(VectorX<S>& flat) const;
  Eigen::Map<const VectorX<S>> gain(const VectorX<S>& flat) const;
  Eigen::Map<VectorX<S>> offset(VectorX<S>& flat) const;
  Eigen::Map<const VectorX<S>> offset(const VectorX<S>& flat) const;

  // The network output (outputSize() x input.cols()), held in the workspace.
  const MatrixX<S>& forward(Workspace& ws, const ConstMatrixRef<S>& input) const;

  // The same, starting from the first layer's pre-activation W0 x + b0 already in
  // ws.outputs[0] (resized by the caller): lets a caller build it more cheaply (see Critic).
  const MatrixX<S>& forwardFromFirstPreactivation(Workspace& ws) const;

  // Back-propagates grad_output through the activations of the last forward(ws, input):
  // grad_parameters (laid out like parameters()) accumulates, grad_input (if not null) is set.
  void backward(VectorRef<S> grad_parameters, MatrixX<S>* grad_input, Workspace& ws,
                const ConstMatrixRef<S>& input, const ConstMatrixRef<S>& grad_output) const;

 private:
  int input_size_ = 0;
  int output_size_ = 0;
  std::vector<int> hidden_sizes_;
  // Offsets into the flat vector: weight and bias of every linear layer, LayerNorm gain and offset.
  std::vector<Eigen::Index> weight_offset_, bias_offset_;
  Eigen::Index gain_offset_ = 0, offset_offset_ = 0;
  // hidden_layer_norm: gain and offset of hidden layer l >= 1, after its bias (index l; 0 unused).
  bool hidden_layer_norm_ = false;
  std::vector<Eigen::Index> hidden_gain_offset_, hidden_offset_offset_;
  Eigen::Index num_parameters_ = 0;
  VectorX<S> parameters_;

  int rowsOf(int l) const { return l < numLinear() - 1 ? hidden_sizes_[l] : output_size_; }
  // The gain of every LayerNorm of linear layers first, first + 1, ... set to 1 (construction,
  // initialize() and reinitializeLastLayers()).
  void setGainsToOne(int first = 0);
  int colsOf(int l) const { return l == 0 ? input_size_ : hidden_sizes_[l - 1]; }
};

extern template class Mlp<float>;
extern template class Mlp<double>;

// A uniform float in [0, 1) from the engine's raw 64-bit output (the same on every standard library).
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace quadruped_mpo
