#include "quadruped_mpo/core/replay_buffer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "quadruped_common/byte_codec.h"
#include "quadruped_common/crc32.h"

namespace quadruped_mpo {

namespace {

// Blob layout: magic, byte-order mark, sizes, counters, one record per transition (oldest first), CRC-32.
constexpr char kMagic[8] = {'Q', 'M', 'P', 'O', 'R', 'P', 'L', '1'};
constexpr uint32_t kByteOrderMark = 0x01020304u;
constexpr std::size_t kHeaderBytes = sizeof(kMagic) + sizeof(uint32_t) + 2 * sizeof(int32_t) + 2 * sizeof(int64_t);
constexpr std::size_t kCrcBytes = sizeof(uint32_t);
// Added to |TD error| before the exponent: no stored transition's chance falls to 0.
constexpr double kPriorityOffset = 1e-3;

// The codec's reader over a blob whose length was checked before reading (a short read is a bug).
quadruped_common::ByteReader blobReader(const std::string& blob, std::size_t begin) {
  return quadruped_common::ByteReader(blob, begin, blob.size(), [](const std::string& what) {
    throw std::invalid_argument("ReplayBuffer::deserialize: blob ends inside its " + what);
  });
}

std::string formatFloat(float value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

}  // namespace

void requireFiniteVector(const ConstVector& v, int expected_size, const std::string& what) {
  // Size first: a wrong layout is the likelier mistake and makes the entries meaningless.
  if (v.size() != expected_size) {
    throw std::invalid_argument(what + " has " + std::to_string(v.size()) + " entries, expected " +
                                std::to_string(expected_size));
  }
  for (int i = 0; i < expected_size; ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(what + "[" + std::to_string(i) + "] is " + formatFloat(v[i]));
    }
  }
}

void ReplayBufferConfig::validate() const {
  // The cap keeps the record arithmetic of serialize() far from overflow.
  if (capacity < 1 || capacity > (int64_t{1} << 34)) {
    throw std::invalid_argument("ReplayBufferConfig.capacity must be in [1, 2^34], got " + std::to_string(capacity));
  }
  if (min_size < 0) {
    throw std::invalid_argument("ReplayBufferConfig.min_size must be >= 0, got " + std::to_string(min_size));
  }
  if (chunk_size < 1) {
    throw std::invalid_argument("ReplayBufferConfig.chunk_size must be >= 1, got " + std::to_string(chunk_size));
  }
  // Both in [0, 1] (Schaul et al.'s ranges): every priority then lies in [1e-3, 3.5e38], so
  // their sum over 2^34 slots stays finite and every stored transition can be drawn.
  if (!(priority_exponent >= 0.0 && priority_exponent <= 1.0)) {
    throw std::invalid_argument("ReplayBufferConfig.priority_exponent must be in [0, 1], got " +
                                std::to_string(priority_exponent));
  }
  if (!(importance_exponent >= 0.0 && importance_exponent <= 1.0)) {
    throw std::invalid_argument("ReplayBufferConfig.importance_exponent must be in [0, 1], got " +
                                std::to_string(importance_exponent));
  }
}

ReplayBuffer::ReplayBuffer(int observation_size, int action_size, const ReplayBufferConfig& config)
    : observation_size_(observation_size), action_size_(action_size), config_(config) {
  config_.validate();
  if (observation_size < 1) {
    throw std::invalid_argument("ReplayBuffer: observation_size must be >= 1, got " + std::to_string(observation_size));
  }
  if (action_size < 1) {
    throw std::invalid_argument("ReplayBuffer: action_size must be >= 1, got " + std::to_string(action_size));
  }
  // A chunk larger than the whole buffer would only waste memory.
  config_.chunk_size = std::min(config_.chunk_size, config_.capacity);
  const int64_t chunk_count = (config_.capacity + config_.chunk_size - 1) / config_.chunk_size;
  chunks_.resize(static_cast<std::size_t>(chunk_count));
  if (config_.track_observation_moments) moments_ = ObservationMoments(observation_size);
  if (prioritized()) priorities_ = SumTree(config_.capacity);
}

void ReplayBuffer::add(const ConstVector& observation, const ConstVector& action, float reward, float discount,
                       const ConstVector& next_observation) {
  // Check everything before touching the storage, so a refusal loses nothing.
  requireFiniteVector(observation, observation_size_, "ReplayBuffer::add: observation");
  requireFiniteVector(action, action_size_, "ReplayBuffer::add: action");
  if (!std::isfinite(reward)) {
    throw std::invalid_argument("ReplayBuffer::add: reward is " + formatFloat(reward));
  }
  if (!(discount >= 0.0f && discount <= 1.0f)) {
    throw std::invalid_argument("ReplayBuffer::add: discount must be in [0, 1], got " + formatFloat(discount));
  }
  requireFiniteVector(next_observation, observation_size_, "ReplayBuffer::add: next_observation");

  // Overwrite the oldest slot once full: FIFO (its observation leaves the moments).
  Chunk& c = writableChunk(head_);
  const int64_t col = column(head_);
  if (config_.track_observation_moments) {
    if (size_ == config_.capacity) moments_.remove(c.observation.col(col));
    moments_.add(observation);
  }
  c.observation.col(col) = observation;
  c.action.col(col) = action;
  c.reward[col] = reward;
  c.discount[col] = discount;
  c.next_observation.col(col) = next_observation;
  // A new transition at the largest priority so far: it is replayed soon at least once.
  if (prioritized()) priorities_.set(leafOf(total_added_), max_priority_);
  head_ = (head_ + 1) % config_.capacity;
  size_ = std::min(size_ + 1, config_.capacity);
  ++total_added_;
}

void ReplayBuffer::sample(TransitionBatch* batch, int batch_size, std::mt19937_64& rng) const {
  if (batch_size < 1) {
    throw std::invalid_argument("ReplayBuffer::sample: batch_size must be >= 1, got " + std::to_string(batch_size));
  }
  if (size_ == 0) {
    throw std::logic_error("ReplayBuffer::sample: the replay is empty");
  }
  // Eigen's resize keeps the memory when the shape is unchanged.
  batch->observation.resize(observation_size_, batch_size);
  batch->action.resize(action_size_, batch_size);
  batch->reward.resize(batch_size);
  batch->discount.resize(batch_size);
  batch->next_observation.resize(observation_size_, batch_size);
  batch->id.resize(static_cast<std::size_t>(batch_size));
  if (prioritized()) {
    batch->weight.resize(batch_size);
  } else {
    batch->weight.resize(0);
  }
  const int64_t oldest_id = total_added_ - size_;
  // Draw an age (0 the oldest), not a slot: a deserialized copy, whose ring starts elsewhere, then
  // samples the same transitions from the same seed, so a resumed run repeats the original.
  for (int j = 0; j < batch_size; ++j) {
    const int64_t age = prioritized() ? prioritizedAge(rng) : uniformIndex(rng, size_);
    batch->id[static_cast<std::size_t>(j)] = oldest_id + age;
    const int64_t slot = slotOf(age);
    const Chunk& c = chunk(slot);
    const int64_t col = column(slot);
    batch->observation.col(j) = c.observation.col(col);
    batch->action.col(j) = c.action.col(col);
    batch->reward[j] = c.reward[col];
    batch->discount[j] = c.discount[col];
    batch->next_observation.col(j) = c.next_observation.col(col);
  }
  // Importance weights (N P(j))^-beta, over the batch's largest: the rarest draw weighs 1.
  if (prioritized()) {
    const double total = priorities_.total();
    // In double, divided before the cast: no ratio of priorities overflows a float on the way.
    std::vector<double>& weights = weight_scratch_;
    weights.resize(static_cast<std::size_t>(batch_size));
    double largest = 0.0;
    for (int j = 0; j < batch_size; ++j) {
      const double p = priorities_.leaf(leafOf(batch->id[static_cast<std::size_t>(j)])) / total;
      weights[static_cast<std::size_t>(j)] = std::pow(static_cast<double>(size_) * p, -config_.importance_exponent);
      largest = std::max(largest, weights[static_cast<std::size_t>(j)]);
    }
    for (int j = 0; j < batch_size; ++j) batch->weight[j] = static_cast<float>(weights[static_cast<std::size_t>(j)] / largest);
  }
}

int64_t ReplayBuffer::prioritizedAge(std::mt19937_64& rng) const {
  // 53 random bits as a double in [0, 1): portable, as uniformIndex. A roundoff past the last
  // stored leaf ends at an empty one: draw again.
  for (;;) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const int64_t leaf = priorities_.find(u * priorities_.total());
    if (leaf >= 0) return ageOfLeaf(leaf);
  }
}

int64_t ReplayBuffer::ageOfLeaf(int64_t leaf) const {
  // The stored ids are [oldest, total_added_), at most capacity of them: one per leaf.
  const int64_t oldest_id = total_added_ - size_;
  return (leaf - leafOf(oldest_id) + config_.capacity) % config_.capacity;
}

void ReplayBuffer::updatePriorities(const std::vector<int64_t>& id, const Eigen::Ref<const Eigen::VectorXf>& td_error) {
  if (!prioritized()) throw std::logic_error("ReplayBuffer::updatePriorities: the replay is uniform (priority_exponent 0)");
  if (static_cast<Eigen::Index>(id.size()) != td_error.size()) {
    throw std::invalid_argument("ReplayBuffer::updatePriorities: " + std::to_string(id.size()) + " ids for " +
                                std::to_string(td_error.size()) + " TD errors");
  }
  const int64_t oldest_id = total_added_ - size_;
  for (std::size_t j = 0; j < id.size(); ++j) {
    const double error = td_error[static_cast<Eigen::Index>(j)];
    if (id[j] < oldest_id || id[j] >= total_added_ || !std::isfinite(error)) continue;
    const double p = std::pow(std::abs(error) + kPriorityOffset, config_.priority_exponent);
    priorities_.set(leafOf(id[j]), p);
    max_priority_ = std::max(max_priority_, p);
  }
}

double ReplayBuffer::priorityAt(int64_t i) const {
  if (!prioritized()) throw std::logic_error("ReplayBuffer::priorityAt: the replay is uniform (priority_exponent 0)");
  if (i < 0 || i >= size_) {
    throw std::out_of_range("ReplayBuffer::priorityAt: index " + std::to_string(i) + " outside [0, " +
                            std::to_string(size_) + ")");
  }
  return priorities_.leaf(leafOf(total_added_ - size_ + i));
}

Transition ReplayBuffer::at(int64_t i) const {
  if (i < 0 || i >= size_) {
    throw std::out_of_range("ReplayBuffer::at: index " + std::to_string(i) + " outside [0, " + std::to_string(size_) +
                            ")");
  }
  const int64_t slot = slotOf(i);
  const Chunk& c = chunk(slot);
  const int64_t col = column(slot);
  Transition t;
  t.observation = c.observation.col(col);
  t.action = c.action.col(col);
  t.reward = c.reward[col];
  t.discount = c.discount[col];
  t.next_observation = c.next_observation.col(col);
  return t;
}

int64_t ReplayBuffer::allocatedTransitions() const {
  int64_t total = 0;
  for (const Chunk& c : chunks_) total += c.reward.size();
  return total;
}

void ReplayBuffer::clear() {
  head_ = 0;
  size_ = 0;
  total_added_ = 0;
  if (config_.track_observation_moments) moments_.clear();
  if (prioritized()) {
    priorities_.clear();
    max_priority_ = 1.0;
  }
}

std::size_t ReplayBuffer::serializedSize() const { return blobBytes(size_); }

std::size_t ReplayBuffer::blobBytes(int64_t transitions) const {
  const std::size_t record_floats = 2 * static_cast<std::size_t>(observation_size_) + action_size_ + 2;
  return kHeaderBytes + static_cast<std::size_t>(transitions) * record_floats * sizeof(float) + momentsBytes() +
         prioritiesBytes(transitions) + kCrcBytes;
}

std::size_t ReplayBuffer::prioritiesBytes(int64_t transitions) const {
  if (!prioritized()) return 0;
  return sizeof(double) + static_cast<std::size_t>(transitions) * sizeof(double);
}

std::size_t ReplayBuffer::momentsBytes() const {
  if (!config_.track_observation_moments) return 0;
  return sizeof(int64_t) + 2 * static_cast<std::size_t>(observation_size_) * sizeof(double);
}

std::string ReplayBuffer::serialize() const {
  std::string out;
  out.reserve(serializedSize());
  serializeTo(&out);
  return out;
}

void ReplayBuffer::serializeTo(std::string* out) const {
  const std::size_t start = out->size();
  quadruped_common::ByteWriter header;
  // Header: what deserialize() checks before reading any record.
  header.putBytes(kMagic, sizeof(kMagic));
  header.put(kByteOrderMark);
  header.put(static_cast<int32_t>(observation_size_));
  header.put(static_cast<int32_t>(action_size_));
  header.put(static_cast<int64_t>(size_));
  header.put(static_cast<int64_t>(total_added_));
  out->append(header.bytes());
  // Records oldest first, so the blob does not depend on where the ring stood; sized once and
  // filled by memcpy (appending field by field is several times slower at 1e6 records).
  out->resize(start + serializedSize() - kCrcBytes);
  char* p = &(*out)[start + kHeaderBytes];
  const std::size_t obs_bytes = observation_size_ * sizeof(float), act_bytes = action_size_ * sizeof(float);
  for (int64_t i = 0; i < size_; ++i) {
    const int64_t slot = slotOf(i);
    const Chunk& c = chunk(slot);
    const int64_t col = column(slot);
    std::memcpy(p, c.observation.col(col).data(), obs_bytes);
    p += obs_bytes;
    std::memcpy(p, c.action.col(col).data(), act_bytes);
    p += act_bytes;
    std::memcpy(p, &c.reward[col], sizeof(float));
    p += sizeof(float);
    std::memcpy(p, &c.discount[col], sizeof(float));
    p += sizeof(float);
    std::memcpy(p, c.next_observation.col(col).data(), obs_bytes);
    p += obs_bytes;
  }
  // The running moments as they stand (track_observation_moments only).
  if (config_.track_observation_moments) {
    std::memcpy(p, &moments_.count, sizeof(int64_t));
    p += sizeof(int64_t);
    std::memcpy(p, moments_.sum.data(), observation_size_ * sizeof(double));
    p += observation_size_ * sizeof(double);
    std::memcpy(p, moments_.sum_squares.data(), observation_size_ * sizeof(double));
    p += observation_size_ * sizeof(double);
  }
  // The largest priority, then each transition's, oldest first (prioritised only).
  if (prioritized()) {
    std::memcpy(p, &max_priority_, sizeof(double));
    p += sizeof(double);
    for (int64_t i = 0; i < size_; ++i) {
      const double leaf = priorityAt(i);
      std::memcpy(p, &leaf, sizeof(double));
      p += sizeof(double);
    }
  }
  const uint32_t crc = quadruped_common::crc32(out->data() + start, out->size() - start);
  out->append(reinterpret_cast<const char*>(&crc), sizeof(crc));
}

void ReplayBuffer::deserialize(const std::string& blob) {
  const std::string where = "ReplayBuffer::deserialize: ";
  // Header checks, in the order that gives the most telling message.
  if (blob.size() < kHeaderBytes + kCrcBytes) {
    throw std::invalid_argument(where + "blob of " + std::to_string(blob.size()) + " bytes is shorter than the " +
                                std::to_string(kHeaderBytes + kCrcBytes) + "-byte header (truncated)");
  }
  if (std::memcmp(blob.data(), kMagic, sizeof(kMagic)) != 0) {
    throw std::invalid_argument(where + "bad magic: not a replay blob of this version");
  }
  quadruped_common::ByteReader header = blobReader(blob, sizeof(kMagic));
  if (header.get<uint32_t>("byte-order mark") != kByteOrderMark) {
    throw std::invalid_argument(where + "byte-order mark differs: the blob was written on another architecture");
  }
  const int32_t observation_size = header.get<int32_t>("observation size");
  const int32_t action_size = header.get<int32_t>("action size");
  const int64_t size = header.get<int64_t>("size");
  const int64_t total_added = header.get<int64_t>("added count");
  if (observation_size != observation_size_ || action_size != action_size_) {
    throw std::invalid_argument(where + "blob holds observation_size " + std::to_string(observation_size) +
                                ", action_size " + std::to_string(action_size) + "; this buffer has " +
                                std::to_string(observation_size_) + ", " + std::to_string(action_size_));
  }
  if (size < 0 || size > config_.capacity) {
    throw std::invalid_argument(where + "blob holds " + std::to_string(size) +
                                " transitions, outside [0, capacity = " + std::to_string(config_.capacity) + "]");
  }
  if (total_added < size) {
    throw std::invalid_argument(where + "blob counts " + std::to_string(total_added) + " added for " +
                                std::to_string(size) + " stored (corrupted)");
  }
  const std::size_t expected = blobBytes(size);
  if (blob.size() != expected) {
    throw std::invalid_argument(where + "blob of " + std::to_string(blob.size()) + " bytes, expected " +
                                std::to_string(expected) + " for " + std::to_string(size) +
                                " transitions (truncated or trailing data)");
  }
  const uint32_t stored_crc = blobReader(blob, expected - kCrcBytes).get<uint32_t>("CRC-32");
  if (quadruped_common::crc32(blob.data(), expected - kCrcBytes) != stored_crc) {
    throw std::invalid_argument(where + "CRC-32 mismatch (corrupted data)");
  }

  // Fill a fresh buffer and swap it in only when complete, so a failure leaves this one as it was.
  // Each record is checked once more as add() would: a hand-made blob with a valid CRC can hold a NaN.
  ReplayBuffer fresh(observation_size_, action_size_, config_);
  const std::size_t obs_bytes = observation_size_ * sizeof(float), act_bytes = action_size_ * sizeof(float);
  quadruped_common::ByteReader records = blobReader(blob, kHeaderBytes);
  for (int64_t i = 0; i < size; ++i) {
    Chunk& c = fresh.writableChunk(i);
    const int64_t col = fresh.column(i);
    records.getBytes(c.observation.col(col).data(), obs_bytes, "observation");
    records.getBytes(c.action.col(col).data(), act_bytes, "action");
    c.reward[col] = records.get<float>("reward");
    c.discount[col] = records.get<float>("discount");
    records.getBytes(c.next_observation.col(col).data(), obs_bytes, "next observation");
    const float discount = c.discount[col];
    if (!c.observation.col(col).allFinite() || !c.action.col(col).allFinite() || !std::isfinite(c.reward[col]) ||
        !(discount >= 0.0f && discount <= 1.0f) || !c.next_observation.col(col).allFinite()) {
      throw std::invalid_argument(where + "record " + std::to_string(i) +
                                  " holds a non-finite value or a discount outside [0, 1]");
    }
  }
  if (config_.track_observation_moments) {
    fresh.moments_.count = records.get<int64_t>("observation count");
    records.getBytes(fresh.moments_.sum.data(), observation_size_ * sizeof(double), "observation sums");
    records.getBytes(fresh.moments_.sum_squares.data(), observation_size_ * sizeof(double), "observation squares");
    if (fresh.moments_.count != size || !fresh.moments_.sum.allFinite() || !fresh.moments_.sum_squares.allFinite()) {
      throw std::invalid_argument(where + "observation moments of " + std::to_string(fresh.moments_.count) +
                                  " observations for " + std::to_string(size) + " stored (corrupted)");
    }
  }
  // Each priority at its id's leaf, as the original's tree holds them: the same draws follow.
  if (prioritized()) {
    fresh.max_priority_ = records.get<double>("largest priority");
    if (!(std::isfinite(fresh.max_priority_) && fresh.max_priority_ > 0.0)) {
      throw std::invalid_argument(where + "largest priority is " + std::to_string(fresh.max_priority_) +
                                  ", not finite and > 0 (corrupted)");
    }
    for (int64_t i = 0; i < size; ++i) {
      const double leaf = records.get<double>("priorities");
      if (!(std::isfinite(leaf) && leaf > 0.0)) {
        throw std::invalid_argument(where + "priority of record " + std::to_string(i) + " is " + std::to_string(leaf) +
                                    ", not finite and > 0 (corrupted)");
      }
      fresh.priorities_.set(fresh.leafOf(total_added - size + i), leaf);
    }
  }
  fresh.head_ = size % config_.capacity;
  fresh.size_ = size;
  fresh.total_added_ = total_added;
  std::swap(chunks_, fresh.chunks_);
  head_ = fresh.head_;
  size_ = fresh.size_;
  total_added_ = fresh.total_added_;
  moments_ = std::move(fresh.moments_);
  std::swap(priorities_, fresh.priorities_);
  max_priority_ = fresh.max_priority_;
}

int64_t ReplayBuffer::slotOf(int64_t i) const {
  // The oldest sits at head_ once the ring has wrapped, at 0 before.
  const int64_t oldest = size_ < config_.capacity ? 0 : head_;
  return (oldest + i) % config_.capacity;
}

ReplayBuffer::Chunk& ReplayBuffer::writableChunk(int64_t slot) {
  Chunk& c = chunks_[static_cast<std::size_t>(slot / config_.chunk_size)];
  // Allocate on first write; the last chunk holds only what remains of the capacity.
  if (c.reward.size() == 0) {
    const int64_t start = (slot / config_.chunk_size) * config_.chunk_size;
    const Eigen::Index columns = static_cast<Eigen::Index>(std::min(config_.chunk_size, config_.capacity - start));
    c.observation.resize(observation_size_, columns);
    c.action.resize(action_size_, columns);
    c.reward.resize(columns);
    c.discount.resize(columns);
    c.next_observation.resize(observation_size_, columns);
  }
  return c;
}

int64_t ReplayBuffer::uniformIndex(std::mt19937_64& rng, int64_t n) {
  // Reject the top partial block of 2^64 so that every index is equally likely.
  const uint64_t range = static_cast<uint64_t>(n);
  const uint64_t limit = UINT64_MAX - UINT64_MAX % range;
  uint64_t r;
  do {
    r = rng();
  } while (r >= limit);
  return static_cast<int64_t>(r % range);
}

}  // namespace quadruped_mpo
