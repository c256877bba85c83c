#include "quadruped_mpo/core/sum_tree.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace quadruped_mpo {

SumTree::SumTree(int64_t leaves) : leaves_(leaves) {
  if (leaves < 1) throw std::invalid_argument("SumTree: leaves must be >= 1, got " + std::to_string(leaves));
  base_ = 1;
  while (base_ < leaves) base_ *= 2;
  nodes_.assign(static_cast<std::size_t>(2 * base_), 0.0);
}

void SumTree::set(int64_t i, double value) {
  int64_t node = base_ + i;
  nodes_[static_cast<std::size_t>(node)] = value;
  // Each parent from its children, not by adding the change: no drift, and order-free.
  for (node /= 2; node >= 1; node /= 2) {
    nodes_[static_cast<std::size_t>(node)] =
        nodes_[static_cast<std::size_t>(2 * node)] + nodes_[static_cast<std::size_t>(2 * node + 1)];
  }
}

int64_t SumTree::find(double mass) const {
  int64_t node = 1;
  // Down from the root: left when the mass falls in the left child's sum, else right with it taken off.
  while (node < base_) {
    const double left = nodes_[static_cast<std::size_t>(2 * node)];
    if (mass < left) {
      node = 2 * node;
    } else {
      mass -= left;
      node = 2 * node + 1;
    }
  }
  return nodes_[static_cast<std::size_t>(node)] > 0.0 ? node - base_ : -1;
}

void SumTree::clear() { std::fill(nodes_.begin(), nodes_.end(), 0.0); }

}  // namespace quadruped_mpo
