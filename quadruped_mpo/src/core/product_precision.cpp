#include "quadruped_mpo/core/product_precision.h"

#include <algorithm>
#include <atomic>
#include <map>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "quadruped_mpo/core/openblas_sgemm.h"

#ifdef QUADRUPED_HAVE_ONEDNN
#include <oneapi/dnnl/dnnl.h>
#include <oneapi/dnnl/dnnl.hpp>
#endif
#ifdef _OPENMP
#include <omp.h>
#endif

namespace quadruped_mpo {

namespace {

std::atomic<ProductPrecision> g_precision{ProductPrecision::kFloat32};
std::atomic<std::int64_t> g_onednn_products{0};
std::atomic<std::int64_t> g_openblas_products{0};

// The names and precisions parseProductPrecision knows, in the order the choices are listed.
constexpr std::pair<const char*, ProductPrecision> kPrecisions[] = {
    {"float32", ProductPrecision::kFloat32},
    {"float32_onednn", ProductPrecision::kFloat32OneDnn},
    {"float32_mixed", ProductPrecision::kFloat32Mixed},
    {"bfloat16", ProductPrecision::kBfloat16},
};

// The sizes m, n, k of out (m x n) = op(a) (m x k) * op(b) (k x n); std::invalid_argument naming
// `where` when the operands do not fit together or into out.
std::tuple<Eigen::Index, Eigen::Index, Eigen::Index> productShape(const char* where, const MatrixRef<float>& out,
                                                                  const ConstMatrixRef<float>& a, bool transpose_a,
                                                                  const ConstMatrixRef<float>& b, bool transpose_b) {
  const Eigen::Index m = transpose_a ? a.cols() : a.rows();
  const Eigen::Index k = transpose_a ? a.rows() : a.cols();
  const Eigen::Index n = transpose_b ? b.rows() : b.cols();
  if (out.rows() != m || out.cols() != n || (transpose_b ? b.cols() : b.rows()) != k) {
    throw std::invalid_argument(std::string(where) + ": shapes do not match");
  }
  return {m, n, k};
}

// out (+)= op(a) * op(b) through OpenBLAS's column-major cblas_sgemm (loaded: openblas_sgemm.h).
void runOpenBlas(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a, const ConstMatrixRef<float>& b,
                 bool transpose_b, bool accumulate, Eigen::Index m, Eigen::Index n, Eigen::Index k) {
  openBlasSgemm()(kCblasColMajor, transpose_a ? kCblasTrans : kCblasNoTrans,
                  transpose_b ? kCblasTrans : kCblasNoTrans, static_cast<int>(m), static_cast<int>(n),
                  static_cast<int>(k), 1.0f, a.data(), static_cast<int>(a.outerStride()), b.data(),
                  static_cast<int>(b.outerStride()), accumulate ? 1.0f : 0.0f, out.data(),
                  static_cast<int>(out.outerStride()));
  g_openblas_products.fetch_add(1, std::memory_order_relaxed);
}

#ifdef QUADRUPED_HAVE_ONEDNN

// The strides of op(x) for a column-major x with leading dimension ld: x itself {1, ld}, its
// transpose {ld, 1} (oneDNN's dims are logical rows, columns).
dnnl::memory::dims stridesOf(bool transpose, Eigen::Index ld) {
  return transpose ? dnnl::memory::dims{ld, 1} : dnnl::memory::dims{1, ld};
}

// One product shape's primitives: two reorders (float32 in the caller's layout to bfloat16 in the
// kernel's) and the matmul, with the bfloat16 buffers they share. Built once per shape and thread.
struct Bf16Kernel {
  dnnl::memory::desc src_f32, weights_f32, dst_f32;
  dnnl::memory src_bf16, weights_bf16;
  dnnl::reorder to_src, to_weights;
  dnnl::matmul matmul;
};

// The shape, layouts, accumulation and team size a kernel was built for.
using KernelKey = std::tuple<Eigen::Index, Eigen::Index, Eigen::Index, bool, bool, Eigen::Index, Eigen::Index, bool, int>;

struct Bf16Context {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  std::map<KernelKey, Bf16Kernel> kernels;
};

// Each thread its own engine, stream and kernels: the learner's OpenMP chunks call in parallel.
Bf16Context& context() {
  thread_local Bf16Context ctx;
  return ctx;
}

// oneDNN computes row-major dst(M x N) = src(M x K) * weights(K x N). A column-major out (m x n) is
// a row-major out^T (n x m) = op(b)^T (n x k) * op(a)^T (k x m), so src is op(b)^T and the weights
// op(a)^T, both described over the caller's float32 memory by strides alone.
Bf16Kernel buildKernel(Bf16Context& ctx, Eigen::Index m, Eigen::Index n, Eigen::Index k, bool transpose_a,
                       bool transpose_b, Eigen::Index ld_a, Eigen::Index ld_b, bool accumulate) {
  using dt = dnnl::memory::data_type;
  using tag = dnnl::memory::format_tag;
  Bf16Kernel kernel;
  kernel.src_f32 = dnnl::memory::desc({n, k}, dt::f32, stridesOf(!transpose_b, ld_b));
  kernel.weights_f32 = dnnl::memory::desc({k, m}, dt::f32, stridesOf(!transpose_a, ld_a));
  kernel.dst_f32 = dnnl::memory::desc({n, m}, dt::f32, dnnl::memory::dims{m, 1});
  // The kernel picks its own bfloat16 layouts (blocked weights), the reorders convert into them.
  const dnnl::memory::desc src_any({n, k}, dt::bf16, tag::any), weights_any({k, m}, dt::bf16, tag::any);
  dnnl::primitive_attr attr;
  if (accumulate) {
    dnnl::post_ops sum;
    sum.append_sum(1.0f);
    attr.set_post_ops(sum);
  }
  const dnnl::matmul::primitive_desc pd(dnnl::matmul::desc(src_any, weights_any, kernel.dst_f32), attr, ctx.engine);
  kernel.src_bf16 = dnnl::memory(pd.src_desc(), ctx.engine);
  kernel.weights_bf16 = dnnl::memory(pd.weights_desc(), ctx.engine);
  kernel.to_src = dnnl::reorder(dnnl::reorder::primitive_desc(ctx.engine, kernel.src_f32, ctx.engine, pd.src_desc()));
  kernel.to_weights =
      dnnl::reorder(dnnl::reorder::primitive_desc(ctx.engine, kernel.weights_f32, ctx.engine, pd.weights_desc()));
  kernel.matmul = dnnl::matmul(pd);
  return kernel;
}

// The OpenMP team oneDNN may use: the learner's threads (Eigen::nbThreads, as Eigen's own products)
// outside parallel regions, one inside (the learner's chunks already spread over the cores).
int teamSize() {
#ifdef _OPENMP
  return omp_in_parallel() ? 1 : Eigen::nbThreads();
#else
  return 1;
#endif
}

// Sets the calling thread's OpenMP team for oneDNN and restores it on leaving, errors included.
class TeamGuard {
 public:
  explicit TeamGuard(int team) {
#ifdef _OPENMP
    saved_ = omp_get_max_threads();
    omp_set_num_threads(team);
#else
    (void)team;
#endif
  }
  ~TeamGuard() {
#ifdef _OPENMP
    omp_set_num_threads(saved_);
#endif
  }
  TeamGuard(const TeamGuard&) = delete;
  TeamGuard& operator=(const TeamGuard&) = delete;

 private:
  int saved_ = 1;
};

// out (+)= op(a) * op(b) through oneDNN's sgemm on one thread (the learner spreads its chunks over
// the cores itself, and a fixed team keeps the kernel's summation order whatever
// Eigen::nbThreads() is).
void runOneDnn(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a, const ConstMatrixRef<float>& b,
               bool transpose_b, bool accumulate, Eigen::Index m, Eigen::Index n, Eigen::Index k) {
  const TeamGuard guard(1);
  // oneDNN's sgemm is row-major: the column-major out (m x n) is a row-major out^T (n x m) =
  // op(b)^T op(a)^T, each operand's column-major storage read as its row-major transpose.
  const dnnl_status_t status =
      dnnl_sgemm(transpose_b ? 'T' : 'N', transpose_a ? 'T' : 'N', n, m, k, 1.0f, b.data(), b.outerStride(), a.data(),
                 a.outerStride(), accumulate ? 1.0f : 0.0f, out.data(), out.outerStride());
  if (status != dnnl_success) {
    throw std::runtime_error("oneDNN's dnnl_sgemm failed with status " + std::to_string(status));
  }
  g_onednn_products.fetch_add(1, std::memory_order_relaxed);
}

#endif  // QUADRUPED_HAVE_ONEDNN

}  // namespace

ProductPrecision parseProductPrecision(const std::string& text) {
  for (const auto& [name, precision] : kPrecisions) {
    if (text == name) return precision;
  }
  throw std::invalid_argument("matrix product precision '" + text + "' is not one of " + productPrecisionChoices(", "));
}

const char* productPrecisionName(ProductPrecision precision) {
  for (const auto& [name, value] : kPrecisions) {
    if (value == precision) return name;
  }
  return "float32";
}

std::string productPrecisionChoices(const std::string& separator) {
  std::string choices;
  for (const auto& entry : kPrecisions) choices += (choices.empty() ? "" : separator) + entry.first;
  return choices;
}

std::string oneDnnUnavailable() {
#ifndef QUADRUPED_HAVE_ONEDNN
  return "float32_onednn products need oneDNN (Debian: libdnnl-dev), which this build was made without";
#else
  // One thread per product is held through OpenMP (TeamGuard): a oneDNN on another CPU runtime
  // (TBB, a thread pool) would spread each product over every core.
  if (dnnl_version()->cpu_runtime != DNNL_RUNTIME_OMP) {
    return "float32_onednn products need a oneDNN built on OpenMP (its thread count is held at one per "
           "product); this one uses another CPU runtime";
  }
  return "";
#endif
}

std::string bf16Unavailable() {
#ifndef QUADRUPED_HAVE_ONEDNN
  return "bfloat16 products need oneDNN (Debian: libdnnl-dev), which this build was made without";
#else
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512bf16")) {
    return "bfloat16 products need a CPU with avx512_bf16 (AVX-512 BF16 dot products); this one has none";
  }
  return "";
#endif
}

std::string mixedUnavailable() {
  const std::string no_onednn = oneDnnUnavailable();
  if (!no_onednn.empty()) return "float32_mixed products need oneDNN: " + no_onednn;
  const std::string no_openblas = openBlasUnavailable();
  if (!no_openblas.empty()) return "float32_mixed products need OpenBLAS's sgemm: " + no_openblas;
  return "";
}

std::string precisionUnavailable(ProductPrecision precision) {
  switch (precision) {
    case ProductPrecision::kFloat32: return "";
    case ProductPrecision::kBfloat16: return bf16Unavailable();
    case ProductPrecision::kFloat32OneDnn: return oneDnnUnavailable();
    case ProductPrecision::kFloat32Mixed: return mixedUnavailable();
  }
  return "";
}

void setProductPrecision(ProductPrecision precision) {
  const std::string why = precisionUnavailable(precision);
  if (!why.empty()) throw std::runtime_error(why);
  g_precision = precision;
}

ProductPrecision productPrecision() { return g_precision; }

bool bf16Product(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a, const ConstMatrixRef<float>& b,
                 bool transpose_b, bool accumulate) {
#ifndef QUADRUPED_HAVE_ONEDNN
  (void)out, (void)a, (void)transpose_a, (void)b, (void)transpose_b, (void)accumulate;
  return false;
#else
  const auto [m, n, k] = productShape("bf16Product", out, a, transpose_a, b, transpose_b);
  // Float32 for small products, views with gaps between columns, or a precision switched off.
  if (g_precision != ProductPrecision::kBfloat16) return false;
  if (std::min({m, n, k}) < kMinBf16ProductSide || out.outerStride() != out.rows()) return false;
  const int team = teamSize();
  Bf16Context& ctx = context();
  // The kernel of this shape, built on first use with the team oneDNN will run on.
  const KernelKey key{m, n, k, transpose_a, transpose_b, a.outerStride(), b.outerStride(), accumulate, team};
  auto found = ctx.kernels.find(key);
  const TeamGuard guard(team);
  if (found == ctx.kernels.end()) {
    found = ctx.kernels
                .emplace(key, buildKernel(ctx, m, n, k, transpose_a, transpose_b, a.outerStride(), b.outerStride(),
                                          accumulate))
                .first;
  }
  Bf16Kernel& kernel = found->second;
  // Round both inputs to bfloat16 in the kernel's layouts, then multiply into out in float32.
  dnnl::memory src(kernel.src_f32, ctx.engine, const_cast<float*>(b.data()));
  dnnl::memory weights(kernel.weights_f32, ctx.engine, const_cast<float*>(a.data()));
  dnnl::memory dst(kernel.dst_f32, ctx.engine, out.data());
  kernel.to_src.execute(ctx.stream, src, kernel.src_bf16);
  kernel.to_weights.execute(ctx.stream, weights, kernel.weights_bf16);
  kernel.matmul.execute(ctx.stream, {{DNNL_ARG_SRC, kernel.src_bf16},
                                     {DNNL_ARG_WEIGHTS, kernel.weights_bf16},
                                     {DNNL_ARG_DST, dst}});
  ctx.stream.wait();
  return true;
#endif
}

std::int64_t oneDnnProductCount() { return g_onednn_products.load(std::memory_order_relaxed); }

bool oneDnnProduct(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a,
                   const ConstMatrixRef<float>& b, bool transpose_b, bool accumulate) {
#ifndef QUADRUPED_HAVE_ONEDNN
  (void)out, (void)a, (void)transpose_a, (void)b, (void)transpose_b, (void)accumulate;
  return false;
#else
  const auto [m, n, k] = productShape("oneDnnProduct", out, a, transpose_a, b, transpose_b);
  if (g_precision != ProductPrecision::kFloat32OneDnn) return false;
  if (std::min(m, n) < kMinOneDnnOutputSide) return false;
  runOneDnn(out, a, transpose_a, b, transpose_b, accumulate, m, n, k);
  return true;
#endif
}

ProductKernel mixedProductKernel(Eigen::Index m, Eigen::Index n, Eigen::Index k) {
  if (m >= kMinOpenBlasRows && std::min(n, k) >= kMinOpenBlasSide && m * n * k >= kMinOpenBlasVolume) {
    return ProductKernel::kOpenBlas;
  }
  if (std::min(m, n) >= kMinOneDnnOutputSide) return ProductKernel::kOneDnn;
  return ProductKernel::kEigen;
}

const char* productKernelName(ProductKernel kernel) {
  switch (kernel) {
    case ProductKernel::kEigen: return "Eigen";
    case ProductKernel::kOneDnn: return "oneDNN";
    case ProductKernel::kOpenBlas: return "OpenBLAS";
  }
  return "Eigen";
}

std::int64_t openBlasProductCount() { return g_openblas_products.load(std::memory_order_relaxed); }

bool mixedProduct(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a,
                  const ConstMatrixRef<float>& b, bool transpose_b, bool accumulate) {
  const auto [m, n, k] = productShape("mixedProduct", out, a, transpose_a, b, transpose_b);
  if (g_precision != ProductPrecision::kFloat32Mixed) return false;
  // The kernel the shape is given; setProductPrecision made sure both libraries are there.
  switch (mixedProductKernel(m, n, k)) {
    case ProductKernel::kEigen: return false;
    case ProductKernel::kOpenBlas:
      runOpenBlas(out, a, transpose_a, b, transpose_b, accumulate, m, n, k);
      return true;
    case ProductKernel::kOneDnn:
#ifdef QUADRUPED_HAVE_ONEDNN
      runOneDnn(out, a, transpose_a, b, transpose_b, accumulate, m, n, k);
      return true;
#else
      return false;
#endif
  }
  return false;
}

bool float32KernelProduct(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a,
                          const ConstMatrixRef<float>& b, bool transpose_b, bool accumulate) {
  switch (productPrecision()) {
    case ProductPrecision::kFloat32OneDnn: return oneDnnProduct(out, a, transpose_a, b, transpose_b, accumulate);
    case ProductPrecision::kFloat32Mixed: return mixedProduct(out, a, transpose_a, b, transpose_b, accumulate);
    case ProductPrecision::kFloat32:
    case ProductPrecision::kBfloat16: return false;
  }
  return false;
}

}  // namespace quadruped_mpo
