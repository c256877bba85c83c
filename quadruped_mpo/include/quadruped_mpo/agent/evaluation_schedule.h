// When actor 0 evaluates, and from which start states: a block of `episodes` evaluation episodes
// (the mean action, nothing learnt) after every `interval` training episodes (AgentConfig::
// evaluation_interval, evaluation_episodes; interval 0 never evaluates). Only finished episodes
// move the schedule: an interrupted one is run again as the same kind.
#pragma once

#include <cstdint>
#include <string>

namespace quadruped_mpo {

class EvaluationSchedule {
 public:
  EvaluationSchedule(int interval, int episodes) : interval_(interval), episodes_(episodes) {}

  // Whether the next episode to begin is an evaluation episode.
  bool nextEvaluates() const { return interval_ > 0 && training_since_evaluation_ >= interval_; }
  // The reset seed of the next episode (quadruped_common::episodeSeed): a training episode gets
  // episode id `episodes_finished` of the run's seed, as the sim node's own sequence would; an
  // evaluation episode the j-th seed of the fixed set (j its place in its block), whatever the
  // run's seed, so every evaluation of every run measures its policy from the same start states.
  std::uint64_t nextSeed(std::uint64_t run_seed, std::int64_t episodes_finished) const;

  // A training episode finished.
  void trainingFinished() { ++training_since_evaluation_; }
  // An evaluation episode finished; true when it was its block's last.
  bool evaluationFinished();

  // The reset seed of the j-th start state of the evaluation set: ids from kSeedBase of kSetSeed.
  static std::uint64_t evaluationSeed(int j);
  static constexpr std::uint64_t kSeedBase = std::uint64_t{1} << 62;
  static constexpr std::uint64_t kSetSeed = 20190606;

  // Checkpoints: training episodes since the last block, and the running block's episodes.
  std::int64_t trainingSinceEvaluation() const { return training_since_evaluation_; }
  std::int64_t evaluationsInBlock() const { return evaluations_in_block_; }
  void restore(std::int64_t training_since_evaluation, std::int64_t evaluations_in_block) {
    training_since_evaluation_ = training_since_evaluation;
    evaluations_in_block_ = evaluations_in_block;
  }

 private:
  int interval_;
  int episodes_;
  std::int64_t training_since_evaluation_ = 0;  // training episodes since the last evaluation block
  std::int64_t evaluations_in_block_ = 0;       // evaluation episodes of the running block
};

}  // namespace quadruped_mpo
