// MpoLearner's checkpoint file. Layout (host byte order, checked by a marker):
//   "QMPOCKPT" | u32 version | u32 byte-order marker | u64 payload bytes | payload | u32 CRC-32
// The CRC covers everything before it. The payload holds the config listing (it must match this
// learner's exactly), the parameter counts, then every part of MpoLearner::State.
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/byte_codec.h"
#include "quadruped_common/crc32.h"
#include "quadruped_mpo/core/mpo_learner.h"

namespace quadruped_mpo {

namespace {

constexpr char kMagic[8] = {'Q', 'M', 'P', 'O', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kByteOrder = 0x01020304;
constexpr std::size_t kHeaderBytes = sizeof(kMagic) + 4 + 4 + 8;

// The codec's writer with the learner's blocks: vectors (a u64 size, then floats) and Adam states.
class Writer {
 public:
  template <typename T>
  void put(const T& value) {
    out_.put(value);
  }
  void putString(const std::string& s) { out_.putString(s); }
  void putVector(const Eigen::VectorXf& v) {
    out_.put<std::uint64_t>(static_cast<std::uint64_t>(v.size()));
    out_.putBytes(v.data(), sizeof(float) * static_cast<std::size_t>(v.size()));
  }
  void putAdam(const AdamState& a) {
    put<std::int64_t>(a.steps);
    putVector(a.first_moment);
    putVector(a.second_moment);
  }
  std::string& bytes() { return out_.bytes(); }

 private:
  quadruped_common::ByteWriter out_;
};

// Reads what Writer wrote; every failure names the file and the part being read.
class Reader {
 public:
  Reader(const std::string& bytes, std::size_t begin, std::size_t end, const std::string& path)
      : path_(path), in_(bytes, begin, end, [this](const std::string& what) { fail("payload ends inside " + what); }) {}
  Reader(const Reader&) = delete;  // the short-read handler refers to this reader
  Reader& operator=(const Reader&) = delete;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("MPO checkpoint " + path_ + ": " + what);
  }
  template <typename T>
  T get(const char* what) {
    return in_.get<T>(what);
  }
  std::string getString(const char* what) { return in_.getString(what); }
  // A vector that must have expected entries (the learner's own size).
  Eigen::VectorXf getVector(const char* what, Eigen::Index expected) {
    const std::uint64_t size = get<std::uint64_t>(what);
    if (size != static_cast<std::uint64_t>(expected)) {
      fail(std::string(what) + " has " + std::to_string(size) + " entries, this learner " + std::to_string(expected));
    }
    Eigen::VectorXf v(expected);
    in_.getBytes(v.data(), size * sizeof(float), what);
    // A learner never saves non-finite numbers (it skips such steps): these are not its numbers.
    if (!v.allFinite()) fail(std::string(what) + " holds non-finite values");
    return v;
  }
  // A counter, which cannot be negative.
  std::int64_t getCount(const char* what) {
    const std::int64_t value = get<std::int64_t>(what);
    if (value < 0) fail(std::string(what) + " is " + std::to_string(value) + ", negative");
    return value;
  }
  AdamState getAdam(const char* what, Eigen::Index expected) {
    AdamState a;
    a.steps = getCount(what);
    a.first_moment = getVector(what, expected);
    a.second_moment = getVector(what, expected);
    if ((a.second_moment.array() < 0.0f).any()) fail(std::string(what) + " has a negative second moment");
    return a;
  }
  bool atEnd() const { return in_.atEnd(); }

 private:
  std::string path_;
  quadruped_common::ByteReader in_;
};

// The first line where two config listings differ, for the error message.
std::string firstDifference(const std::string& stored, const std::string& own) {
  std::istringstream a(stored), b(own);
  std::string la, lb;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(a, la));
    const bool more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b) return "";
    if (la != lb || more_a != more_b) {
      return "the file has '" + (more_a ? la : std::string("(nothing)")) + "', this learner '" +
             (more_b ? lb : std::string("(nothing)")) + "'";
    }
  }
}

std::string engineText(const std::mt19937_64& engine) {
  std::ostringstream out;
  out << engine;
  return out.str();
}

}  // namespace

std::string MpoLearner::serialize() const {
  const State& s = state_;
  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.put<std::uint32_t>(kVersion);
  w.put<std::uint32_t>(kByteOrder);
  w.put<std::uint64_t>(0);  // payload size, filled in below
  const std::size_t payload_begin = w.bytes().size();
  w.putString(describe(config_));
  w.put<std::int64_t>(s.policy.network().numParameters());
  w.put<std::int64_t>(s.critic.network().numParameters());
  w.put<std::int64_t>(s.duals.size());
  w.putVector(s.policy.network().parameters());
  w.putVector(s.target_policy.network().parameters());
  w.putVector(s.critic.network().parameters());
  w.putVector(s.target_critic.network().parameters());
  w.putAdam(s.policy_adam);
  w.putAdam(s.critic_adam);
  w.putAdam(s.dual_adam);
  w.putVector(s.duals);
  w.put<std::int64_t>(s.steps);
  w.put<std::int64_t>(s.skipped_updates);
  w.putString(engineText(s.learner_rng));
  w.putString(engineText(s.actor_rng));
  // observation_normalization only (a default checkpoint is what it always was): whether the
  // networks normalise yet, then the normaliser all four share.
  if (config_.observation_normalization) {
    const ObservationNormalizer& normalizer = s.policy.observationNormalizer();
    w.put<std::uint8_t>(normalizer.isIdentity() ? 0 : 1);
    if (!normalizer.isIdentity()) {
      w.putVector(normalizer.shift());
      w.putVector(normalizer.scale());
    }
  }
  const std::uint64_t payload = w.bytes().size() - payload_begin;
  std::memcpy(&w.bytes()[payload_begin - sizeof(payload)], &payload, sizeof(payload));
  w.put<std::uint32_t>(quadruped_common::crc32(w.bytes().data(), w.bytes().size()));
  return std::move(w.bytes());
}

MpoLearner::State MpoLearner::deserialize(const std::string& bytes, const std::string& path) const {
  Reader header(bytes, 0, bytes.size(), path);
  // Framing first: what the file is, which version, whether it is whole, whether it is intact.
  if (bytes.size() < kHeaderBytes + 4) {
    header.fail("truncated: " + std::to_string(bytes.size()) + " bytes, shorter than a header");
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) header.fail("not an MPO checkpoint (bad magic)");
  std::uint32_t version, order;
  std::uint64_t payload;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&order, bytes.data() + 12, 4);
  std::memcpy(&payload, bytes.data() + 16, 8);
  if (order != kByteOrder) header.fail("written with another byte order");
  if (version != kVersion) {
    header.fail("format version " + std::to_string(version) + ", this build reads version " + std::to_string(kVersion));
  }
  if (payload > bytes.size() || kHeaderBytes + payload + 4 != bytes.size()) {
    header.fail("truncated or padded: " + std::to_string(bytes.size()) + " bytes, the header says " +
                std::to_string(kHeaderBytes + payload + 4));
  }
  std::uint32_t stored_crc;
  std::memcpy(&stored_crc, bytes.data() + bytes.size() - 4, 4);
  if (quadruped_common::crc32(bytes.data(), bytes.size() - 4) != stored_crc) header.fail("corrupt (CRC-32 mismatch)");

  Reader r(bytes, kHeaderBytes, bytes.size() - 4, path);
  const std::string difference = firstDifference(r.getString("config"), describe(config_));
  if (!difference.empty()) r.fail("written for another config: " + difference);
  // A fresh state of this learner's shapes, filled from the file.
  State s = state_;
  const Eigen::Index policy_size = s.policy.network().numParameters();
  const Eigen::Index critic_size = s.critic.network().numParameters();
  const Eigen::Index dual_size = s.duals.size();
  if (r.get<std::int64_t>("policy size") != policy_size || r.get<std::int64_t>("critic size") != critic_size ||
      r.get<std::int64_t>("dual size") != dual_size) {
    r.fail("parameter counts differ from this learner's");
  }
  s.policy.network().parameters() = r.getVector("policy", policy_size);
  s.target_policy.network().parameters() = r.getVector("target policy", policy_size);
  s.critic.network().parameters() = r.getVector("critic", critic_size);
  s.target_critic.network().parameters() = r.getVector("target critic", critic_size);
  s.policy_adam = r.getAdam("policy Adam state", policy_size);
  s.critic_adam = r.getAdam("critic Adam state", critic_size);
  s.dual_adam = r.getAdam("dual Adam state", dual_size);
  s.duals = r.getVector("duals", dual_size);
  s.steps = r.getCount("steps");
  s.skipped_updates = r.getCount("skipped updates");
  std::istringstream learner_rng(r.getString("learner random state"));
  std::istringstream actor_rng(r.getString("actor random state"));
  learner_rng >> s.learner_rng;
  actor_rng >> s.actor_rng;
  if (learner_rng.fail() || actor_rng.fail()) r.fail("unreadable random state");
  if (config_.observation_normalization) {
    ObservationNormalizer normalizer;
    const std::uint8_t normalised = r.get<std::uint8_t>("observation normaliser flag");
    if (normalised > 1) r.fail("observation normaliser flag is " + std::to_string(normalised) + ", not 0|1");
    if (normalised == 1) {
      Eigen::VectorXf shift = r.getVector("observation shift", config_.observation_dim);
      Eigen::VectorXf scale = r.getVector("observation scale", config_.observation_dim);
      if ((scale.array() <= 0.0f).any()) r.fail("observation scale holds entries <= 0");
      normalizer = ObservationNormalizer(std::move(shift), std::move(scale));
    }
    setObservationNormalizer(s, normalizer);
  }
  if (!r.atEnd()) r.fail("bytes left after the last field");
  return s;
}

void MpoLearner::save(const std::string& path) const { quadruped_common::writeFileAtomically(path, serialize()); }

void MpoLearner::load(const std::string& path) {
  // Read and check everything first; the learner changes only once all of it is good.
  State loaded = deserialize(quadruped_common::readWholeFile(path), path);
  state_ = std::move(loaded);
}

}  // namespace quadruped_mpo
