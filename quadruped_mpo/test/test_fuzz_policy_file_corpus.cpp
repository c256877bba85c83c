// Replays every file of fuzz/corpus/fuzz_policy_file (the seeds, and what fuzz.sh kept) through the
// fuzz target's LLVMFuzzerTestOneInput, compiled without libFuzzer: a crash or an oracle abort fails
// this test. The committed seeds are valid policy files and must still read.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>

#include "quadruped_mpo/experiment/policy_file.h"
#include "quadruped_fuzz/fuzz_corpus.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

TEST(PolicyFileCorpus, EveryFileRunsThroughTheTarget) {
  const std::size_t files = quadruped_fuzz::replayCorpus(FUZZ_CORPUS_DIR, &LLVMFuzzerTestOneInput);
  EXPECT_GE(files, static_cast<std::size_t>(FUZZ_CORPUS_MIN_FILES)) << FUZZ_CORPUS_DIR;
}

TEST(PolicyFileCorpus, EmptyAndOneByteInputsAreHandled) {
  const std::uint8_t byte[1] = {0};
  EXPECT_EQ(LLVMFuzzerTestOneInput(nullptr, 0), 0);
  EXPECT_EQ(LLVMFuzzerTestOneInput(byte, 1), 0);
}

// The seeds named seed_* are valid files (the fuzzer's start): they read as they are.
TEST(PolicyFileCorpus, TheSeedsRead) {
  int seeds = 0;
  for (const std::string& name : quadruped_fuzz::corpusFiles(FUZZ_CORPUS_DIR)) {
    if (name.find("/seed_") == std::string::npos) continue;
    ++seeds;
    EXPECT_NO_THROW(quadruped_mpo::readPolicyFile(name)) << name;
  }
  EXPECT_GE(seeds, 2);
}
