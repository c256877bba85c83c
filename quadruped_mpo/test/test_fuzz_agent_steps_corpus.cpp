// Replays every file of fuzz/corpus/fuzz_agent_steps (the seeds, and the crashes and new-coverage inputs
// fuzz.sh kept) through the fuzz target's LLVMFuzzerTestOneInput, compiled without libFuzzer: a
// crash, an oracle abort or (in the sanitize.sh build) a sanitizer report fails this test.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>

#include "quadruped_fuzz/fuzz_corpus.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

TEST(AgentStepsCorpus, EveryFileRunsThroughTheTarget) {
  const std::size_t files = quadruped_fuzz::replayCorpus(FUZZ_CORPUS_DIR, &LLVMFuzzerTestOneInput);
  // The committed seeds at least: an emptied or moved corpus must not pass as clean.
  EXPECT_GE(files, static_cast<std::size_t>(FUZZ_CORPUS_MIN_FILES)) << FUZZ_CORPUS_DIR;
}

TEST(AgentStepsCorpus, EmptyAndOneByteInputsAreHandled) {
  const std::uint8_t byte[1] = {0};
  EXPECT_EQ(LLVMFuzzerTestOneInput(nullptr, 0), 0);
  EXPECT_EQ(LLVMFuzzerTestOneInput(byte, 1), 0);
}
