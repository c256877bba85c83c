// One row of a learning curve (what the agent reports at the end of each episode) and the running
// means of the learner's statistics between two rows.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "quadruped_mpo/core/mpo_learner.h"

namespace quadruped_mpo {

struct StatisticsRow {
  std::int64_t gradient_step = 0;      // learner updates so far
  std::int64_t environment_steps = 0;  // training environment steps so far (evaluation steps excluded)
  std::int64_t episode = 0;            // episodes finished so far, this one included (both kinds)
  bool evaluation = false;             // the episode that ended was an evaluation episode
  int episode_steps = 0;               // its length
  // The return of the episode that ended: episode_return for a training episode, evaluation_return
  // for an evaluation one; the other is NaN.
  double episode_return = 0;
  double evaluation_return = 0;
  // Means over the updates since the previous row (NaN when there were none, e.g. before the replay
  // is ready and on evaluation rows).
  double critic_loss = 0;
  double policy_loss = 0;
  double kl_mean = 0;
  double kl_stddev = 0;
  double kl_e_step = 0;
  double temperature = 0;
  double alpha_mean = 0;
  double alpha_stddev = 0;
  double q_mean = 0;
  // E||mu(M_s s) - M_a mu(s)|| of the online policy: on a training row the mean over the updates'
  // batches (replay states) since the previous row; on an evaluation row over the states of the
  // evaluation episode (the gait the mean policy actually walks).
  double policy_mirror_error = 0;
  double gradient_steps_per_second = 0;  // over wall time since the previous row; NaN with no updates
  // torso_upright at the episode's first and last step (NaN without AgentConfig::upright_index).
  double start_upright = std::numeric_limits<double>::quiet_NaN();
  double end_upright = std::numeric_limits<double>::quiet_NaN();
  // The last row of an evaluation block (NaN elsewhere): its episodes' mean return, the share of
  // its back starts that ended upright, and the mean return of its upright starts (EvaluationBlock).
  double evaluation_mean_return = std::numeric_limits<double>::quiet_NaN();
  double righting_rate = std::numeric_limits<double>::quiet_NaN();
  double upright_return = std::numeric_limits<double>::quiet_NaN();
  // Mean over the updates since the previous row of the online policy's stddev (all action
  // dimensions, the batch's next states); NaN like the other means.
  double policy_stddev = 0;
  std::int64_t replay_size = 0;
  std::int64_t skipped_updates = 0;      // updates the learner refused (non-finite loss) so far
  std::int64_t foreign_steps = 0;        // steps reached by an action not the agent's so far (no transition)
};

// The learning-curve CSV's columns, in order (the README's and the plotting script's contract).
const std::vector<std::string>& statisticsColumns();
// row's values in statisticsColumns() order.
std::vector<double> statisticsValues(const StatisticsRow& row);

// The episodes of one evaluation block and what they say about righting. A back start is one
// whose torso_upright at reset is below kBackStartUpright: of 200 random starts of the Move task,
// the 145 that settle on the robot's back under zero controls are those below about 0.5 (8 of the
// 200 fall on the other side of it). It is righted when torso_upright at the episode's end is above
// kRightedUpright (within 60 degrees of upright). An upright start is any other start.
class EvaluationBlock {
 public:
  static constexpr double kBackStartUpright = 0.5;
  static constexpr double kRightedUpright = 0.5;

  void add(double episode_return, double start_upright, double end_upright);
  // Fills row's block fields (NaN where the block had no such start) and starts over.
  void take(StatisticsRow* row);
  std::int64_t episodes() const { return episodes_; }

  // Checkpoints: episodes, back starts, righted back starts, upright starts, return sum, upright
  // return sum. setState throws std::invalid_argument for a wrong size, a non-finite value, or
  // counts that are negative, fractional or do not add up; nothing changes then.
  std::vector<double> state() const;
  void setState(const std::vector<double>& state);

 private:
  std::int64_t episodes_ = 0;
  std::int64_t back_starts_ = 0;
  std::int64_t righted_ = 0;
  std::int64_t upright_starts_ = 0;
  double return_sum_ = 0;
  double upright_return_sum_ = 0;
};

// Sums of the learner's statistics since the last take(); a checkpoint keeps them.
class StatisticsAccumulator {
 public:
  void add(const MpoStatistics& stats);
  // Fills the mean fields of row (NaN when nothing was added) and starts over.
  void take(StatisticsRow* row);
  std::int64_t count() const { return count_; }

  // The sums as doubles, for checkpoints: count, then one sum per mean field.
  std::vector<double> state() const;
  // Throws std::invalid_argument when isStateSize(state.size()) is false, or when the count is not
  // a non-negative integer; nothing changes then.
  void setState(const std::vector<double>& state);
  // state()'s size, or that of a state without the policy stddev's sum (agent checkpoints of
  // version 2 and before), which loads with that sum NaN.
  static bool isStateSize(std::size_t size);

 private:
  static constexpr int kFieldsWithoutPolicyStddev = 10;
  static constexpr int kFields = 11;
  std::int64_t count_ = 0;
  double sums_[kFields] = {};
};

}  // namespace quadruped_mpo
