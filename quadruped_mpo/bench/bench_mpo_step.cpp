// Gradient steps per second of MpoLearner::update, per condition (normal, augmented, mirror_loss,
// equivariant), batch and thread count, at the default preset's sizes or any others, with where
// each step's time goes (UpdatePhaseTimes) and the time to sample a batch from a replay: the
// figure to compare with shared/bench/torch_mpo_step.py on the same machine (bench_vs_pytorch.py).
// kUsage below lists the options; --gemm-peak measures Eigen's float GEMM on one thread instead.
#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_mpo/core/mpo_fields.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_mpo/core/product_precision.h"
#include "quadruped_mpo/core/replay_buffer.h"

namespace {

using quadruped_mpo::MpoConfig;
using quadruped_mpo::MpoLearner;
using quadruped_mpo::MpoMirror;
using quadruped_mpo::TransitionBatch;
using quadruped_symmetry::SignedPermutation;

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) items.push_back(item);
  return items;
}

// text as a whole integer of at least 1; std::invalid_argument naming flag otherwise.
int parseCount(const std::string& flag, const std::string& text) {
  int count = 0;
  quadruped_mpo::parseField(flag, text, &count);
  if (count < 1) throw std::invalid_argument(flag + " must be >= 1, got " + text);
  return count;
}

// A stand-in mirror like the PyTorch script's: a random signed permutation, here an involution
// (pairs swapped) as a real mirror is.
SignedPermutation randomMirror(int n, std::mt19937_64& rng) {
  std::vector<int> order(n), perm(n), sign(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  for (int i = 0; i < n; ++i) perm[i] = i;
  for (int k = 0; k + 1 < n; k += 2) std::swap(perm[order[k]], perm[order[k + 1]]);
  for (int i = 0; i < n; ++i) sign[i] = (rng() & 1) ? 1 : -1;
  // Signs must agree on a swapped pair for an involution: copy the first one's.
  for (int i = 0; i < n; ++i) sign[perm[i]] = sign[i < perm[i] ? i : perm[i]];
  return SignedPermutation(perm, sign);
}

// The PyTorch script's batch: normal observations, uniform actions in [-1, 1], rewards in [0, 1).
TransitionBatch randomBatch(int obs, int act, int batch, std::mt19937_64& rng) {
  std::normal_distribution<float> normal;
  std::uniform_real_distribution<float> uniform;
  TransitionBatch b;
  b.observation = Eigen::MatrixXf::NullaryExpr(obs, batch, [&]() { return normal(rng); });
  b.next_observation = Eigen::MatrixXf::NullaryExpr(obs, batch, [&]() { return normal(rng); });
  b.action = Eigen::MatrixXf::NullaryExpr(act, batch, [&]() { return 2 * uniform(rng) - 1; });
  b.reward = Eigen::VectorXf::NullaryExpr(batch, [&]() { return uniform(rng); });
  b.discount = Eigen::VectorXf::Constant(batch, 0.99f);
  return b;
}

// CPU time of the whole process, all threads.
double cpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Milliseconds to draw one batch of config.batch_size from a replay of 100,000 random
// transitions (the agent's sampling before each update), over `draws` draws.
double replaySampleMs(const MpoConfig& config, int draws, std::mt19937_64& rng) {
  quadruped_mpo::ReplayBufferConfig replay_config;
  replay_config.capacity = 100000;
  quadruped_mpo::ReplayBuffer replay(config.observation_dim, config.action_dim, replay_config);
  const TransitionBatch data = randomBatch(config.observation_dim, config.action_dim, 1000, rng);
  for (int k = 0; k < 100000; ++k) {
    const int j = k % 1000;
    replay.add(data.observation.col(j), data.action.col(j), data.reward(j), data.discount(j),
               data.next_observation.col(j));
  }
  TransitionBatch batch;
  replay.sample(&batch, config.batch_size, rng);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < draws; ++k) replay.sample(&batch, config.batch_size, rng);
  return 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / draws;
}

}  // namespace

// Eigen's float GEMM on one thread at 2048^3, best of five, in GFLOP/s.
double gemmPeak() {
  Eigen::setNbThreads(1);
  const int n = 2048;
  const Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n);
  Eigen::MatrixXf c(n, n);
  c.noalias() = a * b;
  double best = 0;
  for (int k = 0; k < 5; ++k) {
    const auto start = std::chrono::steady_clock::now();
    c.noalias() = a * b;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::max(best, 2.0 * n * n * double(n) / seconds / 1e9);
  }
  return best + 0 * c(0, 0);
}

// The usage, with the default preset's sizes as the defaults.
std::string usage() {
  const MpoConfig defaults;
  return "usage: bench_mpo_step [options]   (gradient steps per second of MpoLearner::update)\n"
         "  --policy-layers A,B,...   policy hidden sizes (" + quadruped_mpo::fieldText(defaults.policy_layers) + ")\n"
         "  --critic-layers A,B,...   critic hidden sizes (" + quadruped_mpo::fieldText(defaults.critic_layers) + ")\n"
         "  --reference               the reference sizes instead: policy 256,256,256, critic 512,512,256\n"
         "  --critic-atoms N          a categorical critic of N atoms, 0: scalar (" + std::to_string(defaults.critic_atoms) + ")\n"
         "  --num-samples N           action samples per state (" + std::to_string(defaults.num_samples) + ")\n"
         "  --batch B,...             batch sizes (256,512)\n"
         "  --threads T,...           thread counts (1,2)\n"
         "  --mode M,...              normal,augmented,mirror_loss,equivariant (all four)\n"
         "  --precision P,...         " + quadruped_mpo::productPrecisionChoices(",") + " (float32)\n"
         "  --steps N                 timed steps per row, after 3 warm-up steps (30)\n"
         "  --gemm-peak               Eigen's float GEMM on one thread, 2048^3, best of 5 (GFLOP/s), and exit\n"
         "  --help                    this text\n";
}

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--gemm-peak") {
    std::printf("Eigen float GEMM, one thread, 2048^3: %.1f GFLOP/s\n", gemmPeak());
    return 0;
  }
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::printf("%s", usage().c_str());
      return 0;
    }
  }
  std::string batches = "256,512", threads = "1,2", modes = "normal,augmented,mirror_loss,equivariant";
  std::string precisions = "float32", steps_text = "30";
  MpoConfig sizes;
  std::string policy_text, critic_text, samples_text, atoms_text;
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--reference") {
      policy_text = "256,256,256";
      critic_text = "512,512,256";
      --i;  // takes no value
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value or is unknown\n%s", flag.c_str(), usage().c_str());
      return 2;
    }
    if (flag == "--policy-layers") {
      policy_text = argv[i + 1];
    } else if (flag == "--critic-layers") {
      critic_text = argv[i + 1];
    } else if (flag == "--critic-atoms") {
      atoms_text = argv[i + 1];
    } else if (flag == "--num-samples") {
      samples_text = argv[i + 1];
    } else if (flag == "--batch") {
      batches = argv[i + 1];
    } else if (flag == "--threads") {
      threads = argv[i + 1];
    } else if (flag == "--mode") {
      modes = argv[i + 1];
    } else if (flag == "--precision") {
      precisions = argv[i + 1];
    } else if (flag == "--steps") {
      steps_text = argv[i + 1];
    } else {
      std::fprintf(stderr, "unknown flag %s\n%s", flag.c_str(), usage().c_str());
      return 2;
    }
  }
  // Every count parsed whole and at least 1 before any measurement.
  std::vector<int> thread_list, batch_list;
  int steps = 0;
  try {
    for (const std::string& t : split(threads)) thread_list.push_back(parseCount("--threads", t));
    for (const std::string& b : split(batches)) batch_list.push_back(parseCount("--batch", b));
    steps = parseCount("--steps", steps_text);
    if (!policy_text.empty()) quadruped_mpo::parseField("--policy-layers", policy_text, &sizes.policy_layers);
    if (!critic_text.empty()) quadruped_mpo::parseField("--critic-layers", critic_text, &sizes.critic_layers);
    if (!samples_text.empty()) sizes.num_samples = parseCount("--num-samples", samples_text);
    if (!atoms_text.empty()) quadruped_mpo::parseField("--critic-atoms", atoms_text, &sizes.critic_atoms);
    sizes.validate();
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  for (const std::string& mode : split(modes)) {
    if (mode != "normal" && mode != "augmented" && mode != "mirror_loss" && mode != "equivariant") {
      std::fprintf(stderr, "unknown mode '%s': expected normal, augmented, mirror_loss or equivariant\n", mode.c_str());
      return 2;
    }
  }
  // Every precision parsed, and bfloat16 checked to run here, before any measurement.
  std::vector<quadruped_mpo::ProductPrecision> precision_list;
  for (const std::string& precision : split(precisions)) {
    try {
      precision_list.push_back(quadruped_mpo::parseProductPrecision(precision));
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "--precision: %s\n", e.what());
      return 2;
    }
    const std::string why = quadruped_mpo::precisionUnavailable(precision_list.back());
    if (!why.empty()) {
      std::fprintf(stderr, "--precision %s: %s\n", precision.c_str(), why.c_str());
      return 2;
    }
  }
  std::printf("Eigen %d.%d.%d, SIMD: %s\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION,
              Eigen::SimdInstructionSetsInUse());
  for (const quadruped_mpo::ProductPrecision precision : precision_list) {
    quadruped_mpo::setProductPrecision(precision);
    for (const int t : thread_list) {
      Eigen::setNbThreads(t);
      for (const int b : batch_list) {
        for (const std::string& mode : split(modes)) {
          MpoConfig config = sizes;
          config.batch_size = b;
          config.condition = quadruped_mpo::parseCondition(mode);
          std::mt19937_64 rng(0);
          // Every mode gets the mirror, so each reports the mirror-error statistic.
          const MpoMirror mirror{randomMirror(config.observation_dim, rng), randomMirror(config.action_dim, rng)};
          MpoLearner learner(config, mirror);
          const TransitionBatch batch = randomBatch(config.observation_dim, config.action_dim, config.batch_size, rng);
          for (int k = 0; k < 3; ++k) learner.update(batch);
          learner.resetPhaseTimes();
          const auto start = std::chrono::steady_clock::now();
          const double cpu_start = cpuSeconds();
          for (int k = 0; k < steps; ++k) learner.update(batch);
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          const double cpu = cpuSeconds() - cpu_start;
          // The CPU-time figure (all threads together) tells how much a busy machine distorted the wall figure.
          std::printf("threads=%d batch=%d N=%d policy=%s critic=%s %-11s %s: %.1f gradient "
                      "steps/s (%.1f per CPU-second)\n",
                      Eigen::nbThreads(), config.batch_size, config.num_samples,
                      quadruped_mpo::fieldText(config.policy_layers).c_str(),
                      quadruped_mpo::fieldText(config.critic_layers).c_str(), mode.c_str(),
                      quadruped_mpo::productPrecisionName(precision), steps / seconds, steps / cpu);
          // Where a step's time goes, in ms per step (the two middle phases overlap on two threads).
          const quadruped_mpo::UpdatePhaseTimes& p = learner.phaseTimes();
          const double ms = 1e3 / static_cast<double>(p.updates);
          std::printf("  ms/step: target policy %.3f, sample actions %.3f, target critic (E-step Q) %.3f, "
                      "critic fit %.3f, policy improvement %.3f (mirror error %.3f), Adam %.3f; total %.3f\n",
                      p.target_policy * ms, p.sample_actions * ms, p.target_critic * ms, p.critic_fit * ms,
                      p.policy_improvement * ms, p.mirror_error * ms, p.adam * ms, 1e3 * seconds / steps);
          std::printf("  ms/step: replay sample of %d from 100,000 transitions %.3f\n", config.batch_size,
                      replaySampleMs(config, steps, rng));
          std::fflush(stdout);
        }
      }
    }
  }
  return 0;
}
