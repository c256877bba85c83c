#include "quadruped_common/seeds.h"

namespace quadruped_common {

namespace {
constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
}  // namespace

std::uint64_t splitmix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t episodeSeed(std::uint64_t base_seed, std::uint64_t episode_id) {
  return splitmix64(splitmix64(base_seed) + (episode_id + 1) * kGolden);
}

std::mt19937_64 seededEngine(std::uint64_t seed, std::uint32_t stream) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), stream};
  return std::mt19937_64(sequence);
}

}  // namespace quadruped_common
