#include "quadruped_mpo/core/product_precision.h"

#include <algorithm>
#include <atomic>
#include <map>
#include <stdexcept>
#include <tuple>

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

#endif  // QUADRUPED_HAVE_ONEDNN

}  // namespace

ProductPrecision parseProductPrecision(const std::string& text) {
  if (text == "float32") return ProductPrecision::kFloat32;
  if (text == "bfloat16") return ProductPrecision::kBfloat16;
  if (text == "float32_onednn") return ProductPrecision::kFloat32OneDnn;
  throw std::invalid_argument("matrix product precision '" + text + "' is not float32, float32_onednn or bfloat16");
}

const char* productPrecisionName(ProductPrecision precision) {
  switch (precision) {
    case ProductPrecision::kFloat32: return "float32";
    case ProductPrecision::kBfloat16: return "bfloat16";
    case ProductPrecision::kFloat32OneDnn: return "float32_onednn";
  }
  return "float32";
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

std::string precisionUnavailable(ProductPrecision precision) {
  switch (precision) {
    case ProductPrecision::kFloat32: return "";
    case ProductPrecision::kBfloat16: return bf16Unavailable();
    case ProductPrecision::kFloat32OneDnn: return oneDnnUnavailable();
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
  // One thread always: the learner spreads its chunks over the cores itself, and a fixed team
  // keeps the kernel's summation order, so the results, whatever Eigen::nbThreads() is.
  const TeamGuard guard(1);
  // oneDNN's sgemm is row-major: the column-major out (m x n) is a row-major out^T (n x m) =
  // op(b)^T op(a)^T, each operand's column-major storage read as its row-major transpose.
  const dnnl_status_t status =
      dnnl_sgemm(transpose_b ? 'T' : 'N', transpose_a ? 'T' : 'N', n, m, k, 1.0f, b.data(), b.outerStride(), a.data(),
                 a.outerStride(), accumulate ? 1.0f : 0.0f, out.data(), out.outerStride());
  if (status != dnnl_success) {
    throw std::runtime_error("oneDnnProduct: dnnl_sgemm failed with status " + std::to_string(status));
  }
  g_onednn_products.fetch_add(1, std::memory_order_relaxed);
  return true;
#endif
}

}  // namespace quadruped_mpo
