#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/crc32.h"

using quadruped_common::crc32;
using quadruped_common::readWholeFile;
using quadruped_common::writeFileAtomically;

namespace {
std::string makeTempDir() {
  char pattern[] = "/tmp/quadruped_common_test_XXXXXX";
  return std::string(mkdtemp(pattern));
}
}  // namespace

TEST(Crc32, MatchesTheStandardCheckValue) {
  // The check value of CRC-32/ISO-HDLC for "123456789".
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(crc32("", 0), 0u);
}

TEST(Crc32, ContinuesOverSeveralRanges) {
  const std::string text = "mirror the quadruped";
  const uint32_t whole = crc32(text.data(), text.size());
  const uint32_t first = crc32(text.data(), 6);
  EXPECT_EQ(crc32(text.data() + 6, text.size() - 6, first), whole);
}

TEST(AtomicFile, WritesAndReadsBackBinaryContents) {
  const std::string dir = makeTempDir();
  const std::string path = dir + "/file.bin";
  std::string contents("a\0b\xff", 4);
  writeFileAtomically(path, contents);
  EXPECT_EQ(readWholeFile(path), contents);
  writeFileAtomically(path, "second");
  EXPECT_EQ(readWholeFile(path), "second");
}

TEST(AtomicFile, UnwritableDirectoryKeepsNothingHalfWrittenAndNamesThePath) {
  const std::string path = "/nonexistent_dir_for_test/checkpoint.bin";
  try {
    writeFileAtomically(path, "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, FailedWriteLeavesThePreviousVersion) {
  if (geteuid() == 0) {
    // Root ignores directory permissions; fill the target's place with a directory instead.
    const std::string dir = makeTempDir();
    const std::string path = dir + "/target";
    ASSERT_EQ(mkdir(path.c_str(), 0700), 0);
    EXPECT_THROW(writeFileAtomically(path, "new"), std::runtime_error);
    struct stat st {};
    ASSERT_EQ(stat(path.c_str(), &st), 0);
    EXPECT_TRUE(S_ISDIR(st.st_mode));
    return;
  }
  const std::string dir = makeTempDir();
  const std::string path = dir + "/target";
  writeFileAtomically(path, "old");
  ASSERT_EQ(chmod(dir.c_str(), 0500), 0);
  EXPECT_THROW(writeFileAtomically(path, "new"), std::runtime_error);
  chmod(dir.c_str(), 0700);
  EXPECT_EQ(readWholeFile(path), "old");
}

TEST(AtomicFile, MissingFileErrorNamesThePath) {
  try {
    readWholeFile("/tmp/definitely_missing_quadruped_file");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("definitely_missing_quadruped_file"), std::string::npos);
  }
}
