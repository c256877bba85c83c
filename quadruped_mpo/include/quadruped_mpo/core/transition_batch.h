// A batch of n-step transitions as the learner consumes it: one sample per column.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace quadruped_mpo {

struct TransitionBatch {
  Eigen::MatrixXf observation;       // obs_dim x B: s_t
  Eigen::MatrixXf action;            // act_dim x B: a_t (as taken, before clipping)
  Eigen::VectorXf reward;            // B: R = sum_{k<n'} gamma^k r_{t+k+1} (n' <= n steps available)
  Eigen::VectorXf discount;          // B: gamma^n' * D, D = 0 only after a termination (never a truncation)
  Eigen::MatrixXf next_observation;  // obs_dim x B: s_{t+n'}, the state to bootstrap from
  // B importance weights of a prioritised replay's draws, in (0, 1], scaling each column's critic
  // loss; empty: every column weighs the same.
  Eigen::VectorXf weight;
  // B replay ids (the count of transitions added before each), for the priorities' update; the
  // learner does not read them.
  std::vector<std::int64_t> id;

  int size() const { return static_cast<int>(observation.cols()); }
};

}  // namespace quadruped_mpo
