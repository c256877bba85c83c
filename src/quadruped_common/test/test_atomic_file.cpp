#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/crc32.h"
#include "quadruped_common/file_size_limit.h"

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

TEST(AtomicFile, AFullDiskLeavesThePreviousVersionAndNoTemporaryFile) {
  const std::string dir = makeTempDir();
  const std::string path = dir + "/checkpoint.bin";
  writeFileAtomically(path, "the previous checkpoint");
  const std::string big(1 << 16, 'x');
  {
    quadruped_common::FileSizeLimit full_disk(4096);
    try {
      writeFileAtomically(path, big);
      ADD_FAILURE() << "a 64 KiB write went through a 4 KiB limit";
    } catch (const std::runtime_error& e) {
      // Names the file and says why.
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("File too large"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(readWholeFile(path), "the previous checkpoint");
  int entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(entry.path().filename(), "checkpoint.bin") << "left behind: " << entry.path();
  }
  EXPECT_EQ(entries, 1);
  // With room again, the next write goes through.
  writeFileAtomically(path, big);
  EXPECT_EQ(readWholeFile(path), big);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, AReadOnlyFileSystemIsRefusedEvenForRoot) {
  // procfs takes no new files, whoever asks.
  const std::string path = "/proc/quadruped_checkpoint.bin";
  try {
    writeFileAtomically(path, "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create a temporary file for '" + path + "'"), std::string::npos)
        << e.what();
  }
}

TEST(AtomicFile, MissingFileErrorNamesThePath) {
  try {
    readWholeFile("/tmp/definitely_missing_quadruped_file");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("definitely_missing_quadruped_file"), std::string::npos);
  }
}
