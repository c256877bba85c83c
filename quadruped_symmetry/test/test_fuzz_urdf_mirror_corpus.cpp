// Replays every file of fuzz/corpus/fuzz_urdf_mirror (the crashes and new-coverage inputs fuzz.sh
// kept) and the URDFs the corpus is seeded with (test/fixtures, the project's own quadruped.urdf)
// through the fuzz target's LLVMFuzzerTestOneInput, compiled without libFuzzer: a crash, an oracle
// abort or (in the sanitize.sh build) a sanitizer report fails this test.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>

#include "quadruped_fuzz/fuzz_corpus.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

TEST(UrdfMirrorCorpus, EveryFileRunsThroughTheTarget) {
  const std::size_t files = quadruped_fuzz::replayCorpus(FUZZ_CORPUS_DIR, &LLVMFuzzerTestOneInput);
  // The committed seeds at least: an emptied or moved corpus must not pass as clean.
  EXPECT_GE(files, static_cast<std::size_t>(FUZZ_CORPUS_MIN_FILES)) << FUZZ_CORPUS_DIR;
}

TEST(UrdfMirrorCorpus, EverySeedUrdfRunsThroughTheTarget) {
  const std::size_t fixtures = quadruped_fuzz::replayCorpus(FUZZ_FIXTURE_DIR, &LLVMFuzzerTestOneInput);
  EXPECT_GE(fixtures, static_cast<std::size_t>(FUZZ_FIXTURE_MIN_FILES)) << FUZZ_FIXTURE_DIR;
  EXPECT_GE(quadruped_fuzz::replayCorpus(FUZZ_ROBOT_URDF_DIR, &LLVMFuzzerTestOneInput), 1u) << FUZZ_ROBOT_URDF_DIR;
}

TEST(UrdfMirrorCorpus, EmptyAndOneByteInputsAreHandled) {
  const std::uint8_t byte[1] = {0};
  EXPECT_EQ(LLVMFuzzerTestOneInput(nullptr, 0), 0);
  EXPECT_EQ(LLVMFuzzerTestOneInput(byte, 1), 0);
}
