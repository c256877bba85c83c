// The GEMM ceiling of one MPO step: every matrix product a normal-MPO update makes (target policy,
// the E-step's target critic in its chunks, the critic fit forward and backward, the M-step's
// policy forward and backward, the mirror-error statistic), each timed alone at its exact shape and
// transposes on one thread with Eigen (as the layers call it), oneDNN's sgemm and OpenBLAS's sgemm
// (loaded at run time when present). The sum of each product's best time is the step's products-only
// ceiling: the step (bench_mpo_step) can at best reach it, and its share of it says how much of
// the step the products are. The column "mixed" names the kernel float32_mixed's shape rule gives
// each product (product_precision.h), and the last line sums its times: how close the rule comes
// to the best kernel per product on this CPU. --help lists the options.
#include <Eigen/Core>

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#ifdef QUADRUPED_HAVE_ONEDNN
#include <oneapi/dnnl/dnnl.h>
#endif
#ifdef _OPENMP
#include <omp.h>
#endif

#include "quadruped_mpo/core/mpo_config.h"
#include "quadruped_mpo/core/mpo_fields.h"
#include "quadruped_mpo/core/openblas_sgemm.h"
#include "quadruped_mpo/core/product_precision.h"

namespace {

// One product: out (m x n) = op(a) * op(b), k the inner size, as a layer writes it; `count` times a step.
struct Product {
  std::string what;
  int m, n, k;
  bool transpose_a, transpose_b;
  int count;
  double flop() const { return 2.0 * m * n * k * count; }
};

// A linear layer's products on `cols` columns: forward W x; backward dW = dY x^T and, unless it is
// the network's first layer, dX = W^T dY.
void addLayer(std::vector<Product>* out, const std::string& where, int in, int units, int cols, int count,
              bool backward, bool first) {
  const std::string layer = where + " " + std::to_string(in) + "->" + std::to_string(units);
  out->push_back({layer + " forward", units, cols, in, false, false, count});
  if (!backward) return;
  out->push_back({layer + " dW", units, in, cols, false, true, count});
  if (!first) out->push_back({layer + " dX", in, cols, units, true, false, count});
}

// A network's layers in -> hidden... -> outputs on `cols` columns.
void addNetwork(std::vector<Product>* out, const std::string& where, int in, const std::vector<int>& hidden,
                int outputs, int cols, int count, bool backward) {
  std::vector<int> sizes{in};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(outputs);
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    addLayer(out, where, sizes[l], sizes[l + 1], cols, count, backward, l == 0);
  }
}

// The products of one normal-MPO update at config's sizes, in the learner's chunking
// (mpo_learner.cpp: 64 states per target-policy chunk; 640 sample columns per target-critic chunk
// up to 128 wide, 160 beyond; the mirror error on 64 states and their mirror images).
std::vector<Product> stepProducts(const quadruped_mpo::MpoConfig& c) {
  std::vector<Product> p;
  const int obs = c.observation_dim, act = c.action_dim, b = c.batch_size, n = c.num_samples;
  const int policy_chunk = std::min(64, b), policy_chunks = (b + policy_chunk - 1) / policy_chunk;
  addNetwork(&p, "target policy", obs, c.policy_layers, 2 * act, policy_chunk, policy_chunks, false);
  // The target critic: W0_obs on the chunk's states once, W0_act and the rest on its samples.
  const int widest = *std::max_element(c.critic_layers.begin(), c.critic_layers.end());
  const int states = std::max(1, (widest <= 128 ? 640 : 160) / n), chunks = (b + states - 1) / states;
  const int h0 = c.critic_layers[0];
  p.push_back({"target critic obs->" + std::to_string(h0) + " forward", h0, states, obs, false, false, chunks});
  p.push_back({"target critic act->" + std::to_string(h0) + " forward", h0, states * n, act, false, false, chunks});
  std::vector<int> rest(c.critic_layers.begin() + 1, c.critic_layers.end());
  std::vector<int> sizes{h0};
  sizes.insert(sizes.end(), rest.begin(), rest.end());
  sizes.push_back(1);
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    addLayer(&p, "target critic", sizes[l], sizes[l + 1], states * n, chunks, false, false);
  }
  addNetwork(&p, "critic fit", obs + act, c.critic_layers, 1, b, 1, true);
  addNetwork(&p, "M-step policy", obs, c.policy_layers, 2 * act, b, 1, true);
  addNetwork(&p, "mirror error", obs, c.policy_layers, 2 * act, std::min(64, b), 2, false);
  return p;
}

using Clock = std::chrono::steady_clock;

// Best seconds of one call of f over `repeats` timed rounds of enough calls to last ~2 ms each.
double bestSeconds(const std::function<void()>& f, int repeats) {
  f();
  int calls = 1;
  for (;;) {
    const auto start = Clock::now();
    for (int i = 0; i < calls; ++i) f();
    if (std::chrono::duration<double>(Clock::now() - start).count() > 2e-3 || calls > (1 << 20)) break;
    calls *= 2;
  }
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    for (int i = 0; i < calls; ++i) f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count() / calls);
  }
  return best;
}

std::string usage() {
  const quadruped_mpo::MpoConfig d;
  return "usage: bench_gemm_ceiling [options]   (the matrix products of one MPO step, each timed alone)\n"
         "  --policy-layers A,B,...   policy hidden sizes (" + quadruped_mpo::fieldText(d.policy_layers) + ")\n"
         "  --critic-layers A,B,...   critic hidden sizes (" + quadruped_mpo::fieldText(d.critic_layers) + ")\n"
         "  --reference               policy 256,256,256, critic 512,512,256\n"
         "  --num-samples N           action samples per state (" + std::to_string(d.num_samples) + ")\n"
         "  --batch B                 batch size (" + std::to_string(d.batch_size) + ")\n"
         "  --repeats R               timed rounds per product and kernel, the best kept (7)\n"
         "  --help                    this text\n";
}

}  // namespace

int main(int argc, char** argv) {
  quadruped_mpo::MpoConfig config;
  int repeats = 7;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--help" || flag == "-h") {
        std::printf("%s", usage().c_str());
        return 0;
      }
      if (flag == "--reference") {
        config.policy_layers = {256, 256, 256};
        config.critic_layers = {512, 512, 256};
        continue;
      }
      if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value or is unknown");
      const std::string value = argv[++i];
      if (flag == "--policy-layers") {
        quadruped_mpo::parseField(flag, value, &config.policy_layers);
      } else if (flag == "--critic-layers") {
        quadruped_mpo::parseField(flag, value, &config.critic_layers);
      } else if (flag == "--num-samples") {
        quadruped_mpo::parseField(flag, value, &config.num_samples);
      } else if (flag == "--batch") {
        quadruped_mpo::parseField(flag, value, &config.batch_size);
      } else if (flag == "--repeats") {
        quadruped_mpo::parseField(flag, value, &repeats);
        if (repeats < 1) throw std::invalid_argument("--repeats must be >= 1, got " + value);
      } else {
        throw std::invalid_argument("unknown flag " + flag);
      }
    }
    config.validate();
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n%s", e.what(), usage().c_str());
    return 2;
  }
  // Eigen's GEMM packs its operands into buffers it allocates on each call; above 128 KB (the
  // wide critics' products) a cold process's malloc maps and trims them each time, page-faulting
  // them anew, 3.5x the product's time at 512 x 160 x 512. A learner's heap, warm after its first
  // steps, keeps them (the same environment variables change nothing in bench_mpo_step), so the
  // heap is kept here too.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // One thread for every kernel: Eigen's own setting, oneDNN's OpenMP team, OpenBLAS's pool.
  Eigen::setNbThreads(1);
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  const quadruped_mpo::CblasSgemm openblas = quadruped_mpo::openBlasSgemm();
  std::printf("Eigen %d.%d.%d (%s); oneDNN sgemm: %s; OpenBLAS: %s\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
              EIGEN_MINOR_VERSION, Eigen::SimdInstructionSetsInUse(),
#ifdef QUADRUPED_HAVE_ONEDNN
              "yes",
#else
              "not in this build",
#endif
              quadruped_mpo::openBlasDescription().c_str());
  std::printf("policy %s, critic %s, batch %d, N %d: one thread, best of %d rounds per product\n\n",
              quadruped_mpo::fieldText(config.policy_layers).c_str(), quadruped_mpo::fieldText(config.critic_layers).c_str(),
              config.batch_size, config.num_samples, repeats);
  std::printf("%-38s %5s %5s %5s %3s %3s %5s %9s %9s %9s %9s %9s %9s\n", "product", "m", "n", "k", "tA", "tB", "count",
              "MFLOP", "Eigen us", "oneDNN us", "OpenBLAS", "best", "mixed");

  // Each kernel's peak first: one 2048^3 product, the figure the step's shares are taken of.
  std::vector<Product> products{{"peak: 2048^3 (not a step's)", 2048, 2048, 2048, false, false, 1}};
  const std::vector<Product> step = stepProducts(config);
  products.insert(products.end(), step.begin(), step.end());
  double flop = 0, eigen_total = 0, best_total = 0, dnnl_total = 0, openblas_total = 0, mixed_total = 0;
  for (std::size_t index = 0; index < products.size(); ++index) {
    const Product& p = products[index];
    const bool peak = index == 0;
    // Column-major operands as the layers hold them: op(a) is m x k, op(b) is k x n.
    const Eigen::MatrixXf a = p.transpose_a ? Eigen::MatrixXf::Random(p.k, p.m) : Eigen::MatrixXf::Random(p.m, p.k);
    const Eigen::MatrixXf b = p.transpose_b ? Eigen::MatrixXf::Random(p.n, p.k) : Eigen::MatrixXf::Random(p.k, p.n);
    Eigen::MatrixXf out = Eigen::MatrixXf::Zero(p.m, p.n);
    // Eigen: the layers' expressions (dW accumulates, the others overwrite).
    const double eigen = bestSeconds([&] {
      if (p.transpose_b) {
        out.noalias() += a * b.transpose();
      } else if (p.transpose_a) {
        out.noalias() = a.transpose() * b;
      } else {
        out.noalias() = a * b;
      }
    }, repeats);
    double dnnl = 0, blas = 0;
#ifdef QUADRUPED_HAVE_ONEDNN
    // Row-major sgemm on column-major data: out^T = op(b)^T op(a)^T.
    dnnl = bestSeconds([&] {
      dnnl_sgemm(p.transpose_b ? 'T' : 'N', p.transpose_a ? 'T' : 'N', p.n, p.m, p.k, 1.0f, b.data(), b.rows(),
                 a.data(), a.rows(), p.transpose_b ? 1.0f : 0.0f, out.data(), p.m);
    }, repeats);
#endif
    if (openblas != nullptr) {
      using quadruped_mpo::kCblasNoTrans, quadruped_mpo::kCblasTrans;
      blas = bestSeconds([&] {
        openblas(quadruped_mpo::kCblasColMajor, p.transpose_a ? kCblasTrans : kCblasNoTrans,
                 p.transpose_b ? kCblasTrans : kCblasNoTrans, p.m, p.n, p.k, 1.0f, a.data(), a.rows(), b.data(),
                 b.rows(), p.transpose_b ? 1.0f : 0.0f, out.data(), p.m);
      }, repeats);
    }
    // The kernel float32_mixed's rule gives this shape, and its time.
    const quadruped_mpo::ProductKernel rule = quadruped_mpo::mixedProductKernel(p.m, p.n, p.k);
    const double mixed = rule == quadruped_mpo::ProductKernel::kOpenBlas ? blas
                         : rule == quadruped_mpo::ProductKernel::kOneDnn ? dnnl
                                                                         : eigen;
    double best = eigen;
    if (dnnl > 0) best = std::min(best, dnnl);
    if (blas > 0) best = std::min(best, blas);
    if (peak) {
      std::printf("%-38s %5d %5d %5d %3s %3s %5s %9s %9.1f %9.1f %9.1f  GFLOP/s\n", p.what.c_str(), p.m, p.n, p.k, "", "",
                  "", "", p.flop() / eigen / 1e9, dnnl > 0 ? p.flop() / dnnl / 1e9 : 0.0,
                  blas > 0 ? p.flop() / blas / 1e9 : 0.0);
      continue;
    }
    flop += p.flop();
    eigen_total += eigen * p.count;
    dnnl_total += dnnl * p.count;
    openblas_total += blas * p.count;
    best_total += best * p.count;
    mixed_total += mixed * p.count;
    std::printf("%-38s %5d %5d %5d %3s %3s %5d %9.3f %9.2f %9.2f %9.2f %9s %9s\n", p.what.c_str(), p.m, p.n, p.k,
                p.transpose_a ? "T" : "", p.transpose_b ? "T" : "", p.count, p.flop() / 1e6, eigen * p.count * 1e6,
                dnnl * p.count * 1e6, blas * p.count * 1e6,
                best == eigen ? "Eigen" : best == dnnl ? "oneDNN" : "OpenBLAS", quadruped_mpo::productKernelName(rule));
  }
  std::printf("\nproducts of one step: %.4f GFLOP\n", flop / 1e9);
  auto line = [&](const char* kernel, double seconds) {
    if (seconds <= 0) return;
    std::printf("%-30s %8.3f ms a step, %6.1f GFLOP/s, ceiling %7.1f steps/s\n", kernel, seconds * 1e3,
                flop / seconds / 1e9, 1.0 / seconds);
  };
  line("Eigen alone", eigen_total);
  line("oneDNN sgemm alone", dnnl_total);
  line("OpenBLAS sgemm alone", openblas_total);
  line("best kernel per product", best_total);
  // The rule's sum only where every kernel it names was timed.
  if (dnnl_total > 0 && openblas_total > 0) line("float32_mixed's kernels", mixed_total);
  return 0;
}
