#include "quadruped_mpo/core/openblas_sgemm.h"

#include <dlfcn.h>

namespace quadruped_mpo {

namespace {

// What loading found: the function, the library's description, or the reason there is none.
struct OpenBlas {
  CblasSgemm sgemm = nullptr;
  std::string description;
};

OpenBlas load() {
  OpenBlas found;
  for (const char* name : {"libopenblas.so.0", "libopenblas.so"}) {
    void* handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) continue;
    auto sgemm = reinterpret_cast<CblasSgemm>(dlsym(handle, "cblas_sgemm"));
    if (sgemm == nullptr) continue;
    // One thread: the learner spreads its chunks over the cores itself, and a fixed team keeps
    // each product's summation order whatever the learner's thread count.
    auto set_threads = reinterpret_cast<void (*)(int)>(dlsym(handle, "openblas_set_num_threads"));
    if (set_threads == nullptr) continue;
    set_threads(1);
    auto config = reinterpret_cast<char* (*)()>(dlsym(handle, "openblas_get_config"));
    found.sgemm = sgemm;
    found.description = std::string(name) + (config != nullptr ? std::string(" (") + config() + ")" : "");
    return found;
  }
  found.description =
      "no OpenBLAS: neither libopenblas.so.0 nor libopenblas.so with cblas_sgemm and openblas_set_num_threads "
      "could be loaded (Debian: libopenblas0-pthread)";
  return found;
}

// Loaded on first use, once per process (a function-local static: thread-safe).
const OpenBlas& openBlas() {
  static const OpenBlas loaded = load();
  return loaded;
}

}  // namespace

CblasSgemm openBlasSgemm() { return openBlas().sgemm; }

std::string openBlasDescription() { return openBlas().description; }

std::string openBlasUnavailable() { return openBlas().sgemm != nullptr ? "" : openBlas().description; }

}  // namespace quadruped_mpo
