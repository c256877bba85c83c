// Gradient steps per second of MpoLearner::update at the reference sizes (policy 256-256-256,
// critic 512-512-256, N = 20, observation 78, action 12), per condition (normal, augmented,
// mirror_loss, equivariant), on 1 and 2 threads: the figure to compare with
// shared/bench/torch_mpo_step.py on the same machine.
//   bench_mpo_step [--batch 256,512] [--threads 1,2] [--steps 30]
//                  [--mode normal,augmented,mirror_loss,equivariant] [--precision float32,bfloat16]
//   bench_mpo_step --gemm-peak   (Eigen's float GEMM on one thread, 2048^3, best of 5: the
//                                 core's peak that bench_vs_pytorch.py compares the step with)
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

#include "quadruped_mpo/mpo_fields.h"
#include "quadruped_mpo/mpo_learner.h"
#include "quadruped_mpo/product_precision.h"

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

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--gemm-peak") {
    std::printf("Eigen float GEMM, one thread, 2048^3: %.1f GFLOP/s\n", gemmPeak());
    return 0;
  }
  std::string batches = "256,512", threads = "1,2", modes = "normal,augmented,mirror_loss,equivariant";
  std::string precisions = "float32", steps_text = "30";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--batch") {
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
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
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
    const std::string why = quadruped_mpo::bf16Unavailable();
    if (precision_list.back() == quadruped_mpo::ProductPrecision::kBfloat16 && !why.empty()) {
      std::fprintf(stderr, "--precision bfloat16: %s\n", why.c_str());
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
          MpoConfig config;
          // The reference sizes (the project's defaults are smaller; the comparison with PyTorch's
          // step is made at these).
          config.policy_layers = {256, 256, 256};
          config.critic_layers = {512, 512, 256};
          config.batch_size = b;
          // The condition's switch (the agent's applyCondition; the bench links the core only).
          config.augmentation = mode == "augmented";
          config.mirror_loss = mode == "mirror_loss";
          config.equivariant = mode == "equivariant";
          std::mt19937_64 rng(0);
          // Every mode gets the mirror, so each reports the mirror-error statistic.
          const MpoMirror mirror{randomMirror(config.observation_dim, rng), randomMirror(config.action_dim, rng)};
          MpoLearner learner(config, mirror);
          const TransitionBatch batch = randomBatch(config.observation_dim, config.action_dim, config.batch_size, rng);
          for (int k = 0; k < 3; ++k) learner.update(batch);
          const auto start = std::chrono::steady_clock::now();
          const double cpu_start = cpuSeconds();
          for (int k = 0; k < steps; ++k) learner.update(batch);
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          const double cpu = cpuSeconds() - cpu_start;
          // The CPU-time figure (all threads together) tells how much a busy machine distorted the wall figure.
          std::printf("threads=%d batch=%d N=%d policy=256,256,256 critic=512,512,256 %-11s %s: %.1f gradient "
                      "steps/s (%.1f per CPU-second)\n",
                      Eigen::nbThreads(), config.batch_size, config.num_samples, mode.c_str(),
                      quadruped_mpo::productPrecisionName(precision), steps / seconds, steps / cpu);
          std::fflush(stdout);
        }
      }
    }
  }
  return 0;
}
