#include "quadruped_mpo/core/random_normal.h"

#include <cmath>

namespace quadruped_mpo {

void fillStandardNormal(Eigen::MatrixXf& out, std::mt19937_64& rng) {
  const Eigen::Index n = out.size();
  const Eigen::Index pairs = (n + 1) / 2;
  // Scratch kept per thread and grown only, so that a learner's every update (tens of thousands
  // of samples) does not allocate and fault in fresh pages each time.
  thread_local Eigen::ArrayXf u1, u2;
  if (u1.size() < pairs) {
    u1.resize(pairs);
    u2.resize(pairs);
  }
  // Two 24-bit uniforms per engine call: u1 in (0, 1] (its log is finite), u2 in [0, 1).
  for (Eigen::Index k = 0; k < pairs; ++k) {
    const std::uint64_t bits = rng();
    u1(k) = static_cast<float>(((bits >> 40) & 0xFFFFFF) + 1) * 0x1.0p-24f;
    u2(k) = static_cast<float>((bits >> 8) & 0xFFFFFF) * 0x1.0p-24f;
  }
  // In place: u1 becomes the radius, u2 the angle. Aligned maps of exactly `pairs` entries, so that
  // Eigen's vectorised loops split them as they split arrays of that size (the same bits).
  using AlignedArray = Eigen::Map<Eigen::ArrayXf, Eigen::AlignedMax>;
  AlignedArray radius(u1.data(), pairs), angle(u2.data(), pairs);
  radius = (-2.0f * radius.log()).sqrt();
  angle = 6.283185307179586f * angle;
  Eigen::Map<Eigen::ArrayXf> flat(out.data(), n);
  // First half cosines, second half sines, each evaluated straight into out (where out's alignment
  // decides which entries Eigen computes one by one).
  flat.head(pairs) = radius * angle.cos();
  flat.tail(n - pairs) = (radius * angle.sin()).head(n - pairs);
}

}  // namespace quadruped_mpo
