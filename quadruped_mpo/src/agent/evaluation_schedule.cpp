#include "quadruped_mpo/agent/evaluation_schedule.h"

#include "quadruped_common/seeds.h"

namespace quadruped_mpo {

std::uint64_t EvaluationSchedule::nextSeed(std::uint64_t run_seed, std::int64_t episodes_finished) const {
  if (nextEvaluates()) return evaluationSeed(static_cast<int>(evaluations_in_block_));
  return quadruped_common::episodeSeed(run_seed, static_cast<std::uint64_t>(episodes_finished));
}

bool EvaluationSchedule::evaluationFinished() {
  if (++evaluations_in_block_ < episodes_) return false;
  evaluations_in_block_ = 0;
  training_since_evaluation_ = 0;
  return true;
}

std::uint64_t EvaluationSchedule::evaluationSeed(int j) {
  return quadruped_common::episodeSeed(kSetSeed, kSeedBase + static_cast<std::uint64_t>(j));
}

}  // namespace quadruped_mpo
