#include "quadruped_mpo/random_normal.h"

#include <cmath>

namespace quadruped_mpo {

void fillStandardNormal(Eigen::MatrixXf& out, std::mt19937_64& rng) {
  const Eigen::Index n = out.size();
  const Eigen::Index pairs = (n + 1) / 2;
  // Two 24-bit uniforms per engine call: u1 in (0, 1] (its log is finite), u2 in [0, 1).
  Eigen::ArrayXf u1(pairs), u2(pairs);
  for (Eigen::Index k = 0; k < pairs; ++k) {
    const std::uint64_t bits = rng();
    u1(k) = static_cast<float>(((bits >> 40) & 0xFFFFFF) + 1) * 0x1.0p-24f;
    u2(k) = static_cast<float>((bits >> 8) & 0xFFFFFF) * 0x1.0p-24f;
  }
  const Eigen::ArrayXf radius = (-2.0f * u1.log()).sqrt();
  const Eigen::ArrayXf angle = 6.283185307179586f * u2;
  Eigen::Map<Eigen::ArrayXf> flat(out.data(), n);
  // First half cosines, second half sines.
  flat.head(pairs) = radius * angle.cos();
  flat.tail(n - pairs) = (radius * angle.sin()).head(n - pairs);
}

}  // namespace quadruped_mpo
