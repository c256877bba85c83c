// Agent::save and Agent::load: one file holding the learner's checkpoint, the replay, the replay's
// sampling stream and the agent's counters, so that a resumed run continues step for step.
//
// Layout (host byte order, checked): magic "QMPOAGNT", u32 version, u32 byte-order mark, then
// length-prefixed sections: config fingerprint, counters (i64 each), statistics sums (f64),
// evaluation block sums (f64), the foreign steps (i64),
// replay stream state (text), replay blob, learner checkpoint bytes; then the CRC-32 of all before.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/byte_codec.h"
#include "quadruped_common/crc32.h"
#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/agent/checkpoint_config.h"

namespace quadruped_mpo {

namespace {

constexpr char kMagic[8] = {'Q', 'M', 'P', 'O', 'A', 'G', 'N', 'T'};
// 2: the running evaluation block's sums after the statistics sums. Version 1 files (without
// them) still load when no evaluation block was running.
// 3: the count of foreign steps (StepInfo::foreign_action) after the evaluation block; older files
// load with none.
constexpr std::uint32_t kVersion = 3;
constexpr std::uint32_t kOldestVersion = 1;
constexpr std::uint32_t kByteOrderMark = 0x01020304u;

using Writer = quadruped_common::ByteWriter;

// The codec's reader with this format's error: the file and the section cut short.
quadruped_common::ByteReader checkpointReader(const std::string& bytes, std::size_t end, const std::string& path) {
  return quadruped_common::ByteReader(bytes, 0, end, [path](const std::string& what) {
    throw std::runtime_error("agent checkpoint '" + path + "' is truncated in its " + what);
  });
}

// The envelope of the checkpoint in bytes (size, magic, version, byte order, CRC-32), checked; a
// reader at the first section (the fingerprint) and the file's version. fail throws.
template <typename Fail>
quadruped_common::ByteReader openEnvelope(const std::string& bytes, const std::string& path, const Fail& fail,
                                          std::uint32_t* version) {
  const std::size_t header = sizeof(kMagic) + 2 * sizeof(std::uint32_t);
  if (bytes.size() < header + sizeof(std::uint32_t)) fail("is truncated (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) fail("is not an agent checkpoint (bad magic)");
  const std::size_t body = bytes.size() - sizeof(std::uint32_t);
  std::uint32_t stored_crc;
  std::memcpy(&stored_crc, bytes.data() + body, sizeof(stored_crc));
  quadruped_common::ByteReader r = checkpointReader(bytes, body, path);
  r.get<std::uint64_t>("magic");
  *version = r.get<std::uint32_t>("version");
  if (*version < kOldestVersion || *version > kVersion) {
    fail("has version " + std::to_string(*version) + ", expected " + std::to_string(kOldestVersion) + " to " +
         std::to_string(kVersion));
  }
  if (r.get<std::uint32_t>("byte-order mark") != kByteOrderMark) fail("was written with another byte order");
  if (quadruped_common::crc32(bytes.data(), body) != stored_crc) fail("is corrupt (CRC-32 mismatch)");
  return r;
}

// The first line where two fingerprints differ, for the error message.
std::string firstDifference(const std::string& saved, const std::string& current) {
  std::istringstream a(saved), b(current);
  std::string line_a, line_b;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(a, line_a));
    const bool more_b = static_cast<bool>(std::getline(b, line_b));
    if (!more_a && !more_b) return "";
    if (!more_a) line_a = "(nothing)";
    if (!more_b) line_b = "(nothing)";
    if (line_a != line_b) return "saved " + line_a + ", this agent " + line_b;
  }
}

// The learner writes its checkpoint to a file: a scratch file beside the agent's carries it.
std::string learnerScratchPath(const std::string& path) { return path + ".learner.tmp"; }

}  // namespace

std::string agentCheckpointFingerprint(const AgentConfig& config) {
  std::ostringstream out;
  out.precision(17);
  out << describe(config.mpo) << "learner_steps_per_env_step=" << config.learner_steps_per_env_step << '\n'
      << "evaluation_interval=" << config.evaluation_interval << '\n'
      << "evaluation_episodes=" << config.evaluation_episodes << '\n';
  // Named only when set (white noise is the default and lists nothing).
  if (config.exploration_correlation != 0.0f) out << "exploration_correlation=" << config.exploration_correlation << '\n';
  if (config.action_repeat != 1) out << "action_repeat=" << config.action_repeat << '\n';
  return out.str();
}

std::string readAgentCheckpointFingerprint(const std::string& path) {
  const std::string bytes = quadruped_common::readWholeFile(path);
  auto fail = [&path](const std::string& what) { throw std::runtime_error("agent checkpoint '" + path + "' " + what); };
  std::uint32_t version = 0;
  quadruped_common::ByteReader r = openEnvelope(bytes, path, fail, &version);
  return r.getString("config fingerprint");
}

void Agent::save(const std::string& path) const {
  std::lock_guard<std::mutex> learner_lock(learner_mutex_);
  std::lock_guard<std::mutex> lock(mutex_);
  if (anyRunningLocked()) {
    throw std::logic_error("Agent::save('" + path + "'): an episode is running; save between episodes");
  }
  // Updates are out only while an episode runs (each episode's end publishes them).
  if (pipeline_ && pipeline_->busy()) {
    throw std::logic_error("Agent::save('" + path + "'): pipelined updates are still running; drainUpdates() first");
  }
  // The learner's own checkpoint, read back as bytes.
  const std::string scratch = learnerScratchPath(path);
  learner_.save(scratch);
  const std::string learner_bytes = quadruped_common::readWholeFile(scratch);
  std::remove(scratch.c_str());

  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.put(kVersion);
  w.put(kByteOrderMark);
  w.putString(agentCheckpointFingerprint(config_));
  const Counters& c = counters_;
  for (std::int64_t value : {c.environment_steps, c.evaluation_steps, c.episodes, c.training_episodes,
                             c.evaluation_episodes, c.interrupted_episodes, evaluations_.trainingSinceEvaluation(),
                             evaluations_.evaluationsInBlock(), updates_.readySteps(), updates_.scheduledUpdates()}) {
    w.put(value);
  }
  const std::vector<double> sums = statistics_.accumulator().state();
  w.put<std::uint64_t>(sums.size());
  for (double value : sums) w.put(value);
  const std::vector<double> block = statistics_.block().state();
  w.put<std::uint64_t>(block.size());
  for (double value : block) w.put(value);
  w.put(c.foreign_steps);
  std::ostringstream rng;
  rng << replay_rng_;
  w.putString(rng.str());
  // The replay straight into the checkpoint's buffer, sized once for all that follows: the only
  // copy of the replay a checkpoint holds is the buffer it writes. (A serialize()d copy appended to
  // a growing buffer held three, for the seconds of the write, and the allocator kept part of them.)
  const std::size_t replay_bytes = replay_.serializedSize();
  w.bytes().reserve(w.bytes().size() + 2 * sizeof(std::uint64_t) + replay_bytes + learner_bytes.size() +
                    sizeof(std::uint32_t));
  w.put<std::uint64_t>(replay_bytes);
  replay_.serializeTo(&w.bytes());
  w.putString(learner_bytes);
  const std::uint32_t crc = quadruped_common::crc32(w.bytes().data(), w.bytes().size());
  w.put(crc);
  quadruped_common::writeFileAtomically(path, w.bytes());
}

void Agent::load(const std::string& path) {
  std::lock_guard<std::mutex> learner_lock(learner_mutex_);
  std::lock_guard<std::mutex> lock(mutex_);
  // Nothing may still be updating the learner that the file replaces.
  finishUpdatesLocked();
  const std::string bytes = quadruped_common::readWholeFile(path);
  auto fail = [&path](const std::string& what) { throw std::runtime_error("agent checkpoint '" + path + "' " + what); };

  // Envelope: size, checksum, magic, version, byte order.
  std::uint32_t version = 0;
  quadruped_common::ByteReader r = openEnvelope(bytes, path, fail, &version);

  // Config, counters, statistics sums, replay stream: parsed into temporaries first.
  const std::string saved_fingerprint = r.getString("config fingerprint");
  const std::string own_fingerprint = agentCheckpointFingerprint(config_);
  if (saved_fingerprint != own_fingerprint) {
    fail("was saved with another config: " + firstDifference(saved_fingerprint, own_fingerprint));
  }
  Counters c;
  std::int64_t training_since_evaluation = 0, evaluations_in_block = 0, ready_steps = 0, scheduled_updates = 0;
  for (std::int64_t* value : {&c.environment_steps, &c.evaluation_steps, &c.episodes, &c.training_episodes,
                              &c.evaluation_episodes, &c.interrupted_episodes, &training_since_evaluation,
                              &evaluations_in_block, &ready_steps, &scheduled_updates}) {
    *value = r.get<std::int64_t>("counters");
  }
  // The count is checked before it sizes anything: a forged one must not allocate (or throw length_error).
  const auto sum_count = r.get<std::uint64_t>("statistics sums");
  if (!StatisticsAccumulator::isStateSize(sum_count)) fail("has " + std::to_string(sum_count) + " statistics sums");
  std::vector<double> sums(sum_count);
  for (double& value : sums) value = r.get<double>("statistics sums");
  StatisticsAccumulator accumulator;
  EvaluationBlock evaluation_block;
  std::vector<double> block = evaluation_block.state();
  if (version >= 2) {
    const auto block_count = r.get<std::uint64_t>("evaluation block");
    if (block_count != block.size()) fail("has " + std::to_string(block_count) + " evaluation block sums");
    for (double& value : block) value = r.get<double>("evaluation block");
  }
  if (version >= 3) c.foreign_steps = r.get<std::int64_t>("foreign steps");
  // Every number is checked before it is converted or used: a forged NaN count is refused here.
  try {
    accumulator.setState(sums);
    evaluation_block.setState(block);
  } catch (const std::invalid_argument& e) {
    fail(std::string("has bad statistics: ") + e.what());
  }
  std::mt19937_64 rng;
  std::istringstream rng_text(r.getString("replay stream"));
  rng_text >> rng;
  if (!rng_text) fail("has an unreadable replay stream state");

  // The replay into a fresh buffer, so that a failure below leaves this one as it was.
  ReplayBuffer replay(config_.mpo.observation_dim, config_.mpo.action_dim, replay_.config());
  try {
    replay.deserialize(r.getString("replay"));
  } catch (const std::invalid_argument& e) {
    fail(std::string("has a bad replay: ") + e.what());
  }
  const std::string learner_bytes = r.getString("learner checkpoint");
  if (!r.atEnd()) fail("has trailing bytes after its sections");

  // The CRC says the file is intact, not that it is honest: counters that drive loops (the
  // lockstep updates due) must agree with each other and with the replay, or a forged file could
  // make the first step run for ever.
  for (const std::int64_t value : {c.environment_steps, c.evaluation_steps, c.episodes, c.training_episodes,
                                   c.evaluation_episodes, c.interrupted_episodes, training_since_evaluation,
                                   evaluations_in_block, ready_steps, scheduled_updates, c.foreign_steps}) {
    if (value < 0) fail("has a negative counter");
  }
  if (c.episodes != c.training_episodes + c.evaluation_episodes) fail("has episode counters that do not add up");
  if (evaluation_block.episodes() != evaluations_in_block) {
    fail("has an evaluation block of " + std::to_string(evaluation_block.episodes()) + " episodes where its counters say " +
         std::to_string(evaluations_in_block));
  }
  // Every held action put one transition into the replay (all flushed between episodes): one per
  // training step at action_repeat 1, one per at most action_repeat steps otherwise.
  const std::int64_t added = replay.totalAdded();
  if (added > c.environment_steps || added > std::numeric_limits<std::int64_t>::max() / config_.action_repeat ||
      added * config_.action_repeat < c.environment_steps || ready_steps > c.environment_steps) {
    fail("has step counters (" + std::to_string(c.environment_steps) + " env steps, " + std::to_string(ready_steps) +
         " ready) that do not match its replay (" + std::to_string(replay.totalAdded()) + " transitions added)");
  }
  if (config_.schedule != LearnerSchedule::kFreeRunning) {
    const std::string wrong = updates_.check(ready_steps, scheduled_updates);
    if (!wrong.empty()) fail(wrong);
  }

  // The learner last: it keeps its state when it refuses, and nothing can fail after it.
  const std::string scratch = learnerScratchPath(path);
  quadruped_common::writeFileAtomically(scratch, learner_bytes);
  try {
    learner_.load(scratch);
  } catch (const std::exception& e) {
    std::remove(scratch.c_str());
    fail(std::string("has a learner checkpoint that does not load: ") + e.what());
  }
  std::remove(scratch.c_str());

  replay_ = std::move(replay);
  resetActorsLocked();
  replay_rng_ = rng;
  counters_ = c;
  evaluations_.restore(training_since_evaluation, evaluations_in_block);
  updates_.restore(ready_steps, scheduled_updates);
  learner_steps_ = learner_.steps();
  skipped_updates_ = learner_.skippedUpdates();
  statistics_.restore(accumulator, evaluation_block, learner_steps_);
  acting_policy_.reset();
}

}  // namespace quadruped_mpo
