// What the fuzz targets share: reading typed values off libFuzzer's bytes, and an oracle check
// that aborts (so libFuzzer, and the corpus tests, report the input). Header-only, like
// fuzz_corpus.h beside it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace quadruped_fuzz {

// Reads values off the input; zeros once it is used up.
class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return at_ >= size_; }
  template <typename T>
  T get() {
    T value{};
    const std::size_t n = std::min(sizeof(T), size_ - std::min(at_, size_));
    if (n > 0) std::memcpy(&value, data_ + at_, n);
    at_ += sizeof(T);
    return value;
  }
  // count raw doubles.
  std::vector<double> doubles(int count) {
    std::vector<double> v(static_cast<std::size_t>(count));
    for (double& x : v) x = get<double>();
    return v;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

// An oracle failure of `target`: abort with what was violated.
inline void fuzzRequire(bool ok, const char* target, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "%s: invariant violated: %s\n", target, what);
    std::abort();
  }
}

}  // namespace quadruped_fuzz
