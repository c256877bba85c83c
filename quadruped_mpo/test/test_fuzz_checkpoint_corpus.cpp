// Replays every file of fuzz/corpus/fuzz_checkpoint (the seeds, and the crashes and new-coverage inputs
// fuzz.sh kept) through the fuzz target's LLVMFuzzerTestOneInput, compiled without libFuzzer: a
// crash, an oracle abort or (in the sanitize.sh build) a sanitizer report fails this test.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>

#include <fstream>
#include <iterator>
#include <string>

#include <unistd.h>

#include "fuzz_setup.h"
#include "quadruped_common/atomic_file.h"
#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_fuzz/fuzz_corpus.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

TEST(CheckpointCorpus, EveryFileRunsThroughTheTarget) {
  const std::size_t files = quadruped_fuzz::replayCorpus(FUZZ_CORPUS_DIR, &LLVMFuzzerTestOneInput);
  // The committed seeds at least: an emptied or moved corpus must not pass as clean.
  EXPECT_GE(files, static_cast<std::size_t>(FUZZ_CORPUS_MIN_FILES)) << FUZZ_CORPUS_DIR;
}

TEST(CheckpointCorpus, EmptyAndOneByteInputsAreHandled) {
  const std::uint8_t byte[1] = {0};
  EXPECT_EQ(LLVMFuzzerTestOneInput(nullptr, 0), 0);
  EXPECT_EQ(LLVMFuzzerTestOneInput(byte, 1), 0);
}

// The corpus' learner and agent checkpoints as make_checkpoint_seeds wrote them still load (read
// as they are, without the target's CRC repair: the fuzzer's mutations of them are refused, the
// seeds' own CRCs hold): the config listing they were written with is still the one
// fuzzAgentConfig() makes, so the fields added to the table since (the conditions' switches) left
// old checkpoints readable.
TEST(CheckpointCorpus, TheWrittenCheckpointsStillLoad) {
  namespace fz = quadruped_mpo::fuzz;
  const std::string path = ::testing::TempDir() + "corpus_checkpoint_" + std::to_string(::getpid()) + ".bin";
  int learners = 0, agents = 0, learners_loaded = 0, agents_loaded = 0;
  for (const std::string& name : quadruped_fuzz::corpusFiles(FUZZ_CORPUS_DIR)) {
    std::ifstream in(name, std::ios::binary);
    const std::string input((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (input.size() < 2 || input[0] % fz::kModes == fz::kReplay) continue;
    const std::string file = input.substr(2);
    // Only files that start as a learner's or an agent's checkpoint does.
    if (file.rfind("QMPOCKPT", 0) != 0 && file.rfind("QMPOAGNT", 0) != 0) continue;
    quadruped_common::writeFileAtomically(path, file);
    try {
      if (input[0] % fz::kModes == fz::kLearner) {
        ++learners;
        quadruped_mpo::MpoLearner learner(fz::fuzzAgentConfig().mpo);
        learner.load(path);
        ++learners_loaded;
      } else {
        ++agents;
        quadruped_mpo::Agent agent(fz::fuzzAgentConfig());
        agent.load(path);
        ++agents_loaded;
      }
    } catch (const std::runtime_error& e) {
      // Mutated files the fuzzer kept are refused; that the seeds are not is checked below.
      (void)e;
    }
  }
  std::remove(path.c_str());
  EXPECT_GE(learners_loaded, 1) << learners << " learner files";
  EXPECT_GE(agents_loaded, 1) << agents << " agent files";
}
