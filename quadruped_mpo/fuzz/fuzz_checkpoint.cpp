// libFuzzer target: arbitrary bytes as an MPO learner checkpoint, an agent checkpoint or a replay
// blob (fuzz_setup.h gives the input format). Every reader must refuse a bad file with
// an exception (std::runtime_error / std::invalid_argument naming it) or load it; a crash, a
// sanitizer report, a hang or a loaded state that does not save and load again is a bug. Built
// as a fuzzer with -DQUADRUPED_FUZZ=ON (launch_scripts/scripts/fuzz.sh) and replayed over its
// corpus by test_fuzz_checkpoint_corpus in the normal suite.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include "fuzz_setup.h"
#include "quadruped_common/atomic_file.h"
#include "quadruped_common/crc32.h"
#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_mpo/core/replay_buffer.h"

namespace fz = quadruped_mpo::fuzz;

namespace {

// An oracle failure: abort so that libFuzzer (and the corpus test) reports it with the input.
void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_checkpoint: invariant violated: %s\n", what);
    std::abort();
  }
}

std::string& scratchName() {
  static std::string name;
  return name;
}
void removeScratch() { std::filesystem::remove_all(scratchName()); }

// One scratch directory per process, removed at exit (the readers take paths, the agent writes a
// scratch file beside its own); in memory where there is a tmpfs, since every write is fsync'ed.
const std::string& scratchDirectory() {
  if (scratchName().empty()) {
    std::string pattern = (access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
    pattern += "/quadruped_fuzz_checkpoint_XXXXXX";
    require(mkdtemp(&pattern[0]) != nullptr, "mkdtemp");
    scratchName() = pattern;
    std::atexit(removeScratch);
  }
  return scratchName();
}

// The learner checkpoint's header is 24 bytes (magic, version, byte order, payload length).
constexpr std::size_t kLearnerHeader = 24;

// Rewrites the header's payload length and the trailing CRC, as the flags ask.
std::string repair(std::string file, fz::Mode mode, std::uint8_t flags) {
  if (mode == fz::kLearner && (flags & fz::kFixPayloadLength) && file.size() >= kLearnerHeader + 4) {
    const std::uint64_t payload = file.size() - kLearnerHeader - 4;
    std::memcpy(&file[kLearnerHeader - 8], &payload, sizeof(payload));
  }
  if ((flags & fz::kFixCrc) && file.size() >= 4) {
    const std::uint32_t crc = quadruped_common::crc32(file.data(), file.size() - 4);
    std::memcpy(&file[file.size() - 4], &crc, sizeof(crc));
  }
  return file;
}

// A loaded learner saves, and what it saves loads into a fresh learner that saves the same bytes.
void checkLearnerRoundTrip(quadruped_mpo::MpoLearner& learner, const std::string& dir) {
  const std::string first = dir + "/learner_first.bin", second = dir + "/learner_second.bin";
  learner.save(first);
  quadruped_mpo::MpoLearner fresh(fz::fuzzAgentConfig().mpo);
  fresh.load(first);
  fresh.save(second);
  require(quadruped_common::readWholeFile(first) == quadruped_common::readWholeFile(second),
          "a loaded learner's checkpoint reloads to the same bytes");
  // The loaded state acts (NaN parameters give NaN actions, which is the caller's to check).
  learner.act(Eigen::VectorXf::Zero(fz::fuzzAgentConfig().mpo.observation_dim), /*sample=*/true);
}

void loadLearner(const std::string& path, const std::string& dir) {
  quadruped_mpo::MpoLearner learner(fz::fuzzAgentConfig().mpo);
  try {
    learner.load(path);
  } catch (const std::runtime_error&) {
    return;  // refused, with the file named
  }
  checkLearnerRoundTrip(learner, dir);
}

void loadAgent(const std::string& path, const std::string& dir) {
  quadruped_mpo::Agent agent(fz::fuzzAgentConfig());
  try {
    agent.load(path);
  } catch (const std::runtime_error&) {
    return;
  }
  require(agent.betweenEpisodes(), "a loaded agent is between episodes");
  const std::string first = dir + "/agent_first.bin", second = dir + "/agent_second.bin";
  agent.save(first);
  quadruped_mpo::Agent fresh(fz::fuzzAgentConfig());
  fresh.load(first);
  fresh.save(second);
  require(quadruped_common::readWholeFile(first) == quadruped_common::readWholeFile(second),
          "a loaded agent's checkpoint reloads to the same bytes");
  // A short episode on the loaded state (bounded: a forged step counter could schedule any
  // number of catch-up updates, which is not what this target measures).
  if (agent.environmentSteps() < 1000) {
    const float observation[4] = {0.1f, -0.2f, 0.3f, 0.0f};
    quadruped_mpo::StepInfo info;
    info.first = true;
    agent.observe(observation, 4, info);
    info.first = false;
    info.last = info.truncated = true;
    agent.observe(observation, 4, info);
  }
}

void loadReplay(const std::string& blob) {
  const quadruped_mpo::AgentConfig config = fz::fuzzAgentConfig();
  quadruped_mpo::ReplayBuffer replay(config.mpo.observation_dim, config.mpo.action_dim, fz::fuzzReplayConfig());
  try {
    replay.deserialize(blob);
  } catch (const std::invalid_argument&) {
    require(replay.size() == 0, "a refused blob leaves the buffer as it was");
    return;
  }
  // Every transition reads back, re-serializes to the same bytes, and samples.
  require(replay.serialize() == blob, "a loaded replay serializes to its blob");
  for (std::int64_t i = 0; i < replay.size(); ++i) replay.at(i);
  if (replay.size() > 0) {
    quadruped_mpo::TransitionBatch batch;
    std::mt19937_64 rng(1);
    replay.sample(&batch, 3, rng);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const auto mode = static_cast<fz::Mode>(data[0] % fz::kModes);
  const std::uint8_t flags = data[1];
  const std::string file = repair(std::string(reinterpret_cast<const char*>(data) + 2, size - 2), mode, flags);
  if (mode == fz::kReplay) {
    loadReplay(file);
    return 0;
  }
  const std::string& dir = scratchDirectory();
  const std::string path = dir + "/input.bin";
  quadruped_common::writeFileAtomically(path, file);
  if (mode == fz::kLearner) {
    loadLearner(path, dir);
  } else {
    loadAgent(path, dir);
  }
  return 0;
}
