// How the networks' matrix products run: float32 through Eigen (the default), float32 through
// oneDNN's sgemm (float32_onednn: other kernels, 1.5x Eigen's speed on one Zen 5 core at the
// default sizes, bench_gemm_ceiling; results equal to roundoff, not to the bit), float32 through
// the kernel each product's shape is given (float32_mixed: OpenBLAS's sgemm for the large
// products, oneDNN's for the rest, Eigen's below both), or bfloat16 (inputs rounded to bfloat16,
// products accumulated in float32: the avx512_bf16 dot-product instructions, through oneDNN's
// matmul). A process-wide setting, as Eigen::setNbThreads is: train_move --matmul-precision, the
// learner node's matmul_precision, bench_mpo_step --precision. Only the linear layers' products
// with every side at least kMinBf16ProductSide go to bfloat16; everything else (LayerNorm,
// activations, losses, Adam, the acting policy's single columns) stays float32. float32_onednn
// takes every product whose output has at least kMinOneDnnOutputSide rows and columns (oneDNN's
// call costs more than Eigen's whole product below that: a critic's one output row).
#pragma once

#include <cstdint>
#include <string>

#include "quadruped_mpo/core/eigen_types.h"

namespace quadruped_mpo {

enum class ProductPrecision { kFloat32, kBfloat16, kFloat32OneDnn, kFloat32Mixed };

// "float32" | "float32_onednn" | "float32_mixed" | "bfloat16"; anything else throws
// std::invalid_argument naming the value and the choices.
ProductPrecision parseProductPrecision(const std::string& text);
const char* productPrecisionName(ProductPrecision precision);
// The names parseProductPrecision accepts, joined by separator ("float32|float32_onednn|...").
std::string productPrecisionChoices(const std::string& separator);

// Why bfloat16 products cannot run here ("" when they can): a build without oneDNN, or a CPU
// without avx512_bf16 (oneDNN would emulate it, slower than float32).
std::string bf16Unavailable();

// Why float32 products through oneDNN cannot run here ("" when they can): a build without it, or
// a oneDNN on a CPU runtime other than OpenMP. Its kernels depend on the CPU's instruction set, as
// Eigen's do: a run is deterministic on one CPU, not across CPUs.
std::string oneDnnUnavailable();

// Why float32_mixed cannot run here ("" when it can): oneDnnUnavailable(), or no OpenBLAS to
// load (openblas_sgemm.h).
std::string mixedUnavailable();

// Why precision cannot run here: bf16Unavailable() for bfloat16, oneDnnUnavailable() for
// float32_onednn, mixedUnavailable() for float32_mixed, "" for float32 (Eigen's, always there).
std::string precisionUnavailable(ProductPrecision precision);

// Sets the process-wide precision; where precisionUnavailable() is not empty, throws
// std::runtime_error with that reason (the setting is left as it was).
void setProductPrecision(ProductPrecision precision);
ProductPrecision productPrecision();

// Products smaller than this on any side stay float32: oneDNN's per-call cost and the
// conversions outweigh the gain there.
constexpr Eigen::Index kMinBf16ProductSide = 32;
constexpr Eigen::Index kMinOneDnnOutputSide = 8;

// The kernel float32_mixed gives out (m x n) = op(a) (m x k) * op(b) (k x n), by its shape alone
// (so a run is deterministic on one CPU): OpenBLAS's sgemm where the output has at least
// kMinOpenBlasRows rows, n and k are at least kMinOpenBlasSide and m n k at least
// kMinOpenBlasVolume; else oneDNN's where both sides of the output are at least
// kMinOneDnnOutputSide; else Eigen's. Measured on a Zen 3 core (bench_gemm_ceiling, whose "mixed"
// column shows the rule; doc/benchmarks.md), the rule's kernel is within 8% of the fastest for
// every product of both size sets and within 2% over a step: OpenBLAS wins the 512-wide critic's
// products by up to 1.5x over oneDNN, oneDNN nearly every default-size one.
enum class ProductKernel { kEigen, kOneDnn, kOpenBlas };
constexpr Eigen::Index kMinOpenBlasRows = 256, kMinOpenBlasSide = 64, kMinOpenBlasVolume = Eigen::Index(1) << 23;
ProductKernel mixedProductKernel(Eigen::Index m, Eigen::Index n, Eigen::Index k);
const char* productKernelName(ProductKernel kernel);

// out (+)= op(a) * op(b) in bfloat16 (op: transpose when the flag is set; accumulate: add to out,
// else overwrite it), on the calling thread's OpenMP team size outside parallel regions and one
// thread inside. Returns false, touching nothing, when the precision is float32, the product is
// small or out is not contiguous: the caller then does it in float32.
bool bf16Product(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a,
                 const ConstMatrixRef<float>& b, bool transpose_b, bool accumulate);

// out (+)= op(a) * op(b) in float32 through oneDNN's sgemm, on one thread (inside the learner's
// chunks as outside: the results do not depend on the thread count). Returns false, touching
// nothing, when the precision is not float32_onednn or out is smaller than kMinOneDnnOutputSide
// on a side; throws std::invalid_argument (as bf16Product) when the shapes do not fit together.
bool oneDnnProduct(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a,
                   const ConstMatrixRef<float>& b, bool transpose_b, bool accumulate);
// Products oneDNN's sgemm has run in this process, through float32_onednn or float32_mixed (tests
// and benchmarks see which path ran).
std::int64_t oneDnnProductCount();

// out (+)= op(a) * op(b) in float32 through the kernel mixedProductKernel gives its shape, on one
// thread. Returns false, touching nothing, when the precision is not float32_mixed or the kernel
// is Eigen's; throws std::invalid_argument when the shapes do not fit together.
bool mixedProduct(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a,
                  const ConstMatrixRef<float>& b, bool transpose_b, bool accumulate);
// Products OpenBLAS's sgemm has run in this process (through float32_mixed).
std::int64_t openBlasProductCount();

// out (+)= op(a) * op(b) through the float32 kernel the precision gives it: oneDnnProduct under
// float32_onednn, mixedProduct under float32_mixed; false (the caller runs Eigen's) otherwise.
bool float32KernelProduct(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a,
                          const ConstMatrixRef<float>& b, bool transpose_b, bool accumulate);

// The layers' entry point: the double instantiation (finite-difference tests) is never bfloat16.
template <typename S>
bool reducedPrecisionProduct(MatrixRef<S>, const ConstMatrixRef<S>&, bool, const ConstMatrixRef<S>&, bool, bool) {
  return false;
}
template <>
inline bool reducedPrecisionProduct<float>(MatrixRef<float> out, const ConstMatrixRef<float>& a, bool transpose_a,
                                           const ConstMatrixRef<float>& b, bool transpose_b, bool accumulate) {
  if (productPrecision() == ProductPrecision::kBfloat16) {
    return bf16Product(out, a, transpose_a, b, transpose_b, accumulate);
  }
  return float32KernelProduct(out, a, transpose_a, b, transpose_b, accumulate);
}

}  // namespace quadruped_mpo
