#include "quadruped_mpo/core/network_reset.h"

#include <stdexcept>
#include <string>

namespace quadruped_mpo {

void zeroAdamMomentsFrom(AdamState& adam, Eigen::Index first) {
  const Eigen::Index n = adam.first_moment.size();
  if (first < 0 || first > n || adam.second_moment.size() != n) {
    throw std::invalid_argument("zeroAdamMomentsFrom: parameter " + std::to_string(first) + " of moments of " +
                                std::to_string(n) + "/" + std::to_string(adam.second_moment.size()));
  }
  adam.first_moment.tail(n - first).setZero();
  adam.second_moment.tail(n - first).setZero();
}

void resetLastLayers(Mlp<float>& network, AdamState& adam, std::mt19937_64& rng, int layers, float hidden_scale,
                     float output_scale) {
  if (adam.first_moment.size() != network.numParameters()) {
    throw std::invalid_argument("resetLastLayers: Adam moments of " + std::to_string(adam.first_moment.size()) +
                                " for a network of " + std::to_string(network.numParameters()) + " parameters");
  }
  network.reinitializeLastLayers(rng, layers, hidden_scale, output_scale);
  // The reset layers fill the flat vector from the first of them to its end (Mlp::layerOffset).
  zeroAdamMomentsFrom(adam, network.layerOffset(network.numLinear() - layers));
}

}  // namespace quadruped_mpo
