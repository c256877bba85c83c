// FIFO replay of n-step transitions in float32, sampled with replacement into a TransitionBatch:
// uniformly, or in proportion to priorities from the learner's TD errors (prioritised replay,
// Schaul et al. 2016) with importance weights.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "quadruped_mpo/core/observation_normalizer.h"
#include "quadruped_mpo/core/sum_tree.h"
#include "quadruped_mpo/core/transition_batch.h"

namespace quadruped_mpo {

struct ReplayBufferConfig {
  int64_t capacity = 1000000;  // transitions kept; the oldest go first beyond it (Acme's MPO default)
  int64_t min_size = 1000;     // ready() once this many are stored: learning starts
  // Columns allocated at a time: memory grows with the contents, so a 1e6 buffer costs nothing up
  // front and a full one is never copied (no geometric resize of a 700 MB block).
  int64_t chunk_size = 16384;
  // Keep the running moments of the stored observations (observation_normalization); off: no cost.
  bool track_observation_moments = false;
  // Prioritised replay: 0 samples uniformly. Above 0 (at most 1), transition i is drawn with
  // probability p_i / sum p, p_i = (|TD error_i| + 1e-3)^priority_exponent (Schaul et al.'s
  // alpha; theirs 0.6), a new one at the largest p so far (1 before any larger), and the batch
  // carries importance weights (N P(i))^-importance_exponent over their batch maximum (their
  // beta, in [0, 1]). Costs a sum tree of 16 bytes per slot of the capacity rounded up to a power
  // of two (16 MB at 1e6, 32 MB just above 2^20), allocated up front.
  double priority_exponent = 0.0;
  double importance_exponent = 0.4;

  // Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;
};

// One stored transition, read back in FIFO order (tests, debugging, export).
struct Transition {
  Eigen::VectorXf observation;       // s_t
  Eigen::VectorXf action;            // a_t
  float reward = 0.0f;               // n-step discounted reward sum
  float discount = 0.0f;             // gamma^n' * D
  Eigen::VectorXf next_observation;  // s_{t+n'}
};

using ConstVector = Eigen::Ref<const Eigen::VectorXf>;

// Throws std::invalid_argument "<what> has N entries, expected M" or "<what>[i] is nan" (the
// shared input check of the replay and the n-step adder).
void requireFiniteVector(const ConstVector& v, int expected_size, const std::string& what);

class ReplayBuffer {
 public:

  // Sizes must be positive; the config is validated (std::invalid_argument).
  ReplayBuffer(int observation_size, int action_size, const ReplayBufferConfig& config = ReplayBufferConfig());

  // Appends one transition, evicting the oldest when full. Throws std::invalid_argument naming the
  // field for a wrong size, a non-finite entry or a discount outside [0, 1]; nothing changes then.
  void add(const ConstVector& observation, const ConstVector& action, float reward, float discount,
           const ConstVector& next_observation);

  // Fills batch with batch_size transitions drawn uniformly with replacement. The batch is resized
  // only when its shape differs, so a reused batch never reallocates. Throws std::logic_error when
  // empty, std::invalid_argument for batch_size < 1. Draws come from rng's raw 64-bit output (not
  // std::uniform_int_distribution), so a seed gives the same batch with every standard library, and
  // pick ages (not ring slots), so a deserialize()d copy gives the same batch as its original.
  // Prioritised: the draws are in proportion to the priorities instead, and batch->weight holds
  // the importance weights (empty when uniform). batch->id holds each column's id either way.
  void sample(TransitionBatch* batch, int batch_size, std::mt19937_64& rng) const;

  // Prioritised replay: the priority of each transition id[j] still stored from its TD error
  // |td_error[j]| (a later entry of the same id wins); ids evicted since their batch was drawn and
  // non-finite errors are left out. Throws std::logic_error when the replay is uniform,
  // std::invalid_argument when the sizes differ.
  void updatePriorities(const std::vector<int64_t>& id, const Eigen::Ref<const Eigen::VectorXf>& td_error);
  bool prioritized() const { return config_.priority_exponent > 0.0; }
  // The sampling weight p^alpha of the i-th oldest transition (prioritised replay; tests).
  double priorityAt(int64_t i) const;

  // The i-th stored transition, 0 the oldest; throws std::out_of_range.
  Transition at(int64_t i) const;

  int64_t size() const { return size_; }
  int64_t capacity() const { return config_.capacity; }
  bool ready(int64_t min_size) const { return size_ >= min_size; }
  bool ready() const { return ready(config_.min_size); }
  // Transitions ever added, evicted ones included (the insert count of the replay ratio).
  int64_t totalAdded() const { return total_added_; }
  int observationSize() const { return observation_size_; }
  int actionSize() const { return action_size_; }
  const ReplayBufferConfig& config() const { return config_; }
  // Floats allocated so far (grows chunk by chunk).
  int64_t allocatedTransitions() const;

  // Count, sum and sum of squares of the stored transitions' observations, added on insert and
  // removed on eviction (track_observation_moments; empty otherwise).
  const ObservationMoments& observationMoments() const { return moments_; }

  // Drops every transition and the counter; keeps the allocated memory.
  void clear();

  // The contents (oldest first) and totalAdded() as a binary blob with a CRC-32 trailer, for
  // checkpoints. Host byte order, checked when read back.
  std::string serialize() const;
  // serialize()'s blob appended to *out, and its size in bytes: a checkpoint writes the replay
  // straight into its own buffer, sized once, instead of holding a second copy of it.
  void serializeTo(std::string* out) const;
  std::size_t serializedSize() const;
  // Replaces the contents by a serialize() blob. Throws std::invalid_argument naming the problem
  // (bad magic, byte order, sizes that differ from this buffer, more transitions than capacity(),
  // truncated or corrupted data); the buffer is unchanged then. With track_observation_moments the
  // blob also holds the running moments after the records (bit for bit what the running sums were,
  // so a resumed run normalises exactly as the original; sums recomputed from the contents would
  // differ in their last bits).
  void deserialize(const std::string& blob);

 private:
  // Fixed-size blocks of storage, one column per transition.
  struct Chunk {
    Eigen::MatrixXf observation;
    Eigen::MatrixXf action;
    Eigen::VectorXf reward;
    Eigen::VectorXf discount;
    Eigen::MatrixXf next_observation;
  };

  // Bytes of the running moments in a blob: 0 unless track_observation_moments.
  std::size_t momentsBytes() const;
  // Storage slot of the i-th oldest transition.
  int64_t slotOf(int64_t i) const;
  // The chunk holding slot, allocated on first use for writing.
  Chunk& writableChunk(int64_t slot);
  const Chunk& chunk(int64_t slot) const { return chunks_[static_cast<size_t>(slot / config_.chunk_size)]; }
  int64_t column(int64_t slot) const { return slot % config_.chunk_size; }
  // The sum tree's leaf of a transition id: id modulo capacity, so that where the ring's storage
  // starts (a deserialized copy's starts at 0) does not change the tree or its draws.
  int64_t leafOf(int64_t id) const { return id % config_.capacity; }
  // The age (0 the oldest) of the transition at a leaf.
  int64_t ageOfLeaf(int64_t leaf) const;
  // Bytes of a blob of `transitions` (serializedSize() for this buffer's own), and of its
  // priorities: 0 unless prioritised.
  std::size_t blobBytes(int64_t transitions) const;
  std::size_t prioritiesBytes(int64_t transitions) const;
  // The prioritised draw of one age, by mass uniform in [0, total).
  int64_t prioritizedAge(std::mt19937_64& rng) const;
  // Uniform index in [0, n) from the raw generator output, by rejection (unbiased, portable).
  static int64_t uniformIndex(std::mt19937_64& rng, int64_t n);

  int observation_size_;
  int action_size_;
  ReplayBufferConfig config_;
  std::vector<Chunk> chunks_;
  int64_t head_ = 0;  // next slot written
  int64_t size_ = 0;
  int64_t total_added_ = 0;
  ObservationMoments moments_;
  SumTree priorities_;          // prioritised: p^alpha of every stored transition at leafOf(id)
  double max_priority_ = 1.0;   // the largest p^alpha set so far, from 1: a new transition's
  mutable std::vector<double> weight_scratch_;  // sample()'s importance weights before scaling
};

}  // namespace quadruped_mpo
