#include "quadruped_mpo/core/mirror_augmentation.h"

#include <stdexcept>
#include <string>

namespace quadruped_mpo {

void requireMirrorSizes(const MpoMirror& mirror, int observation_size, int action_size) {
  if (mirror.observation.size() != observation_size || mirror.action.size() != action_size) {
    throw std::invalid_argument("mirror has observation size " + std::to_string(mirror.observation.size()) +
                                " and action size " + std::to_string(mirror.action.size()) + ", the learner " +
                                std::to_string(observation_size) + " and " + std::to_string(action_size));
  }
}

MirrorAugmentation::MirrorAugmentation(bool enabled, std::optional<MpoMirror> mirror, int observation_size,
                                       int action_size)
    : enabled_(enabled), mirror_(std::move(mirror)) {
  if (enabled_ && !mirror_) throw std::invalid_argument("MirrorAugmentation: augmentation enabled without a mirror");
  if (mirror_) requireMirrorSizes(*mirror_, observation_size, action_size);
}

void appendMirroredColumns(Eigen::MatrixXf& out, const Eigen::MatrixXf& in,
                           const quadruped_symmetry::SignedPermutation& permutation) {
  if (in.rows() != permutation.size()) {
    throw std::invalid_argument("appendMirroredColumns: " + std::to_string(in.rows()) +
                                " rows, mirror of size " + std::to_string(permutation.size()));
  }
  const Eigen::Index cols = in.cols();
  out.resize(in.rows(), 2 * cols);
  out.leftCols(cols) = in;
  // Columns are contiguous: the permutation maps each one directly into place.
  for (Eigen::Index c = 0; c < cols; ++c) permutation.apply(out.col(cols + c).data(), in.col(c).data());
}

void MirrorAugmentation::policyStates(Eigen::MatrixXf& out, const Eigen::MatrixXf& states) const {
  if (enabled_) {
    appendMirroredColumns(out, states, mirror_->observation);
  } else {
    out = states;
  }
}

void MirrorAugmentation::criticBatch(Eigen::MatrixXf& observations_out, Eigen::MatrixXf& actions_out,
                                     Eigen::VectorXf& targets_out, const Eigen::MatrixXf& observations,
                                     const Eigen::MatrixXf& actions, const Eigen::VectorXf& targets) const {
  if (enabled_) {
    appendMirroredColumns(observations_out, observations, mirror_->observation);
    appendMirroredColumns(actions_out, actions, mirror_->action);
    targets_out.resize(2 * targets.size());
    targets_out << targets, targets;
  } else {
    observations_out = observations;
    actions_out = actions;
    targets_out = targets;
  }
}

void MirrorAugmentation::policySamples(Eigen::MatrixXf& actions_out, Eigen::MatrixXf& weights_out,
                                       const Eigen::MatrixXf& actions, const Eigen::MatrixXf& weights) const {
  if (enabled_) {
    // State-major samples: the mirrored state B + j owns columns (B + j) * N + i, i.e. the
    // mirrored block follows the original one in the same order.
    appendMirroredColumns(actions_out, actions, mirror_->action);
    weights_out.resize(weights.rows(), 2 * weights.cols());
    weights_out << weights, weights;
  } else {
    actions_out = actions;
    weights_out = weights;
  }
}

float policyMirrorError(const GaussianPolicy<float>& policy, GaussianPolicy<float>::Workspace& ws,
                        const MpoMirror& mirror, const Eigen::MatrixXf& observations) {
  requireMirrorSizes(mirror, policy.observationSize(), policy.actionSize());
  const Eigen::Index batch = observations.cols();
  if (batch == 0) return 0.0f;
  // One forward pass over [s | M_s s].
  Eigen::MatrixXf states;
  appendMirroredColumns(states, observations, mirror.observation);
  policy.forward(ws, states);
  Eigen::VectorXf mirrored_mean(policy.actionSize());
  double total = 0;
  for (Eigen::Index j = 0; j < batch; ++j) {
    mirror.action.apply(mirrored_mean.data(), ws.mean.col(j).data());
    total += (ws.mean.col(batch + j) - mirrored_mean).norm();
  }
  return static_cast<float>(total / batch);
}

}  // namespace quadruped_mpo
