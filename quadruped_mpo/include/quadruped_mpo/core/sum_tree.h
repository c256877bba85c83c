// A sum tree over a fixed number of non-negative leaves: set a leaf and find the leaf where a
// prefix sum falls in O(log n), the sampling structure of prioritised replay (Schaul et al. 2016).
#pragma once

#include <cstdint>
#include <vector>

namespace quadruped_mpo {

class SumTree {
 public:
  SumTree() = default;
  // leaves >= 1 leaves, all 0.
  explicit SumTree(int64_t leaves);

  // Sets leaf i to value (finite, >= 0; the caller checks) and the sums above it. Every inner node
  // is recomputed as the sum of its two children, so the tree is a function of its leaves alone:
  // the same leaves set in any order give the same sums to the bit (a restored replay samples as
  // its original).
  void set(int64_t i, double value);
  double leaf(int64_t i) const { return nodes_[static_cast<std::size_t>(base_ + i)]; }
  double total() const { return nodes_.empty() ? 0.0 : nodes_[1]; }
  int64_t leaves() const { return leaves_; }

  // The leaf whose span [sum of the leaves before it, that plus its own value) holds mass, for
  // mass in [0, total()): mass drawn uniformly picks leaf i with probability leaf(i) / total().
  // -1 when the path ends at a leaf of 0 (a mass at or past total(), from roundoff): the caller
  // draws again then.
  int64_t find(double mass) const;

  // Every leaf back to 0.
  void clear();

 private:
  int64_t leaves_ = 0;
  int64_t base_ = 0;           // index of leaf 0: the leaves' count rounded up to a power of two
  std::vector<double> nodes_;  // 1-based heap: node k's children are 2k and 2k + 1
};

}  // namespace quadruped_mpo
