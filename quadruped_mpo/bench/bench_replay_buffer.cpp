// Replay throughput at the reference sizes (78 observations, 12 actions, n = 5, batch 256): n-step
// adds per second, sampled batches per second, serialize/deserialize speed. A program, not a test.
// Usage: bench_replay_buffer [transitions = 1000000]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "quadruped_mpo/core/n_step_adder.h"
#include "quadruped_mpo/core/replay_buffer.h"

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::printf("usage: bench_replay_buffer [TRANSITIONS]   (n-step adds, sampled batches and serialisation\n"
                "  per second at 78 observations, 12 actions, n = 5, batch 256; TRANSITIONS default 1000000)\n");
    return 0;
  }
  long transitions = 1000000;
  if (argc > 1) {
    char* end = nullptr;
    transitions = std::strtol(argv[1], &end, 10);
    if (end == argv[1] || *end != '\0' || transitions < 1) {
      std::fprintf(stderr, "bench_replay_buffer: TRANSITIONS must be a whole number >= 1, got '%s'\n", argv[1]);
      return 2;
    }
  }
  constexpr int kObs = 78, kAct = 12, kBatch = 256, kEpisode = 1000;
  quadruped_mpo::ReplayBuffer replay(kObs, kAct);
  quadruped_mpo::NStepAdder adder(&replay);
  std::mt19937_64 rng(1);
  std::normal_distribution<float> normal;
  Eigen::VectorXf observation(kObs), action(kAct);
  for (int i = 0; i < kObs; ++i) observation[i] = normal(rng);
  for (int i = 0; i < kAct; ++i) action[i] = normal(rng);

  // Environment steps through the adder, 1000-step truncated episodes, until the buffer holds them.
  auto start = std::chrono::steady_clock::now();
  for (long t = 0; t < transitions; ++t) {
    if (t % kEpisode == 0) adder.observeFirst(observation);
    const bool last = (t % kEpisode) == kEpisode - 1;
    observation[t % kObs] += 0.01f;
    adder.add(action, 0.5, 1.0, observation, last, last);
  }
  adder.truncateEpisode();
  const double add_s = secondsSince(start);
  std::printf("adder+replay: %ld steps in %.3f s, %.0f steps/s, %ld stored, %.0f MB allocated\n", transitions, add_s,
              transitions / add_s, static_cast<long>(replay.size()),
              replay.allocatedTransitions() * (2.0 * kObs + kAct + 2) * 4 / 1e6);

  // Batches of 256 as the learner draws them, into one reused batch.
  quadruped_mpo::TransitionBatch batch;
  const int batches = 2000;
  start = std::chrono::steady_clock::now();
  double checksum = 0.0;
  for (int b = 0; b < batches; ++b) {
    replay.sample(&batch, kBatch, rng);
    checksum += batch.reward[0];
  }
  const double sample_s = secondsSince(start);
  std::printf("sample: %d batches of %d in %.3f s, %.0f batches/s (checksum %.1f)\n", batches, kBatch, sample_s,
              batches / sample_s, checksum);

  // The checkpoint blob, both ways.
  start = std::chrono::steady_clock::now();
  const std::string blob = replay.serialize();
  const double write_s = secondsSince(start);
  quadruped_mpo::ReplayBuffer copy(kObs, kAct);
  start = std::chrono::steady_clock::now();
  copy.deserialize(blob);
  const double read_s = secondsSince(start);
  std::printf("serialize: %.0f MB in %.3f s (%.0f MB/s); deserialize %.3f s (%.0f MB/s)\n", blob.size() / 1e6, write_s,
              blob.size() / 1e6 / write_s, read_s, blob.size() / 1e6 / read_s);
  return 0;
}
