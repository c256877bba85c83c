// The project's seeded streams, in one place for the sim and the learner alike (neither depends
// on the other for them): the reset seed of each episode, and independent engines from one seed.
// Pure functions of their inputs, the same on every platform.
#pragma once

#include <cstdint>
#include <random>

namespace quadruped_common {

// splitmix64's output function (Steele, Lea, Flood 2014): a bijection with good avalanche.
std::uint64_t splitmix64(std::uint64_t z);

// The reset seed of episode episode_id of a run (or sim) started with base_seed (splitmix64 of
// both, so nearby base seeds give unrelated episodes).
std::uint64_t episodeSeed(std::uint64_t base_seed, std::uint64_t episode_id);

// An engine for stream `stream` of seed: distinct streams of one seed are independent
// (std::seed_seq's mixing is fixed by the standard). The learner uses streams 1 and 2, the agent
// 3 (replay sampling) and 4 (the free-running actor).
std::mt19937_64 seededEngine(std::uint64_t seed, std::uint32_t stream);

}  // namespace quadruped_common
