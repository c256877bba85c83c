// OpenBLAS's cblas_sgemm, loaded at run time from libopenblas.so.0 (Debian: libopenblas0-pthread)
// and held to one thread: the kernel float32_mixed gives the large products (product_precision.h)
// and the third column of bench_gemm_ceiling. Loaded rather than linked, so a build or a machine
// without OpenBLAS runs everything else, and a process that never asks for it never starts its
// thread pool.
#pragma once

#include <string>

namespace quadruped_mpo {

// cblas_sgemm's signature (CBLAS enums as ints: 102 column-major, 111 no transpose, 112 transpose).
using CblasSgemm = void (*)(int, int, int, int, int, int, float, const float*, int, const float*, int, float, float*,
                            int);
constexpr int kCblasColMajor = 102, kCblasNoTrans = 111, kCblasTrans = 112;

// The loaded function, or nullptr where no OpenBLAS could be loaded. The first call loads it (once
// per process, thread-safe) and sets openblas_set_num_threads(1).
CblasSgemm openBlasSgemm();

// The library loaded and its build ("libopenblas.so.0 (OpenBLAS 0.3.21 ... Zen ...)"), or why none
// could be ("" never).
std::string openBlasDescription();

// Why OpenBLAS's sgemm cannot run here, naming the package to install; "" when it can.
std::string openBlasUnavailable();

}  // namespace quadruped_mpo
