#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/csv_writer.h"

using quadruped_common::CsvWriter;
using quadruped_common::readWholeFile;

namespace {
std::string tempPath(const char* name) {
  char pattern[] = "/tmp/quadruped_csv_test_XXXXXX";
  return std::string(mkdtemp(pattern)) + "/" + name;
}
}  // namespace

TEST(CsvWriter, WritesHeaderAndRows) {
  const std::string path = tempPath("curve.csv");
  {
    CsvWriter csv(path, {"step", "return"});
    csv.writeRow({1, 0.5});
    csv.writeRow({2, 1e-7});
  }
  EXPECT_EQ(readWholeFile(path), "step,return\n1,0.5\n2,1e-07\n");
}

TEST(CsvWriter, AppendKeepsRowsOfTheSameHeader) {
  const std::string path = tempPath("curve.csv");
  { CsvWriter(path, {"a", "b"}).writeRow({1, 2}); }
  { CsvWriter(path, {"a", "b"}, true).writeRow({3, 4}); }
  EXPECT_EQ(readWholeFile(path), "a,b\n1,2\n3,4\n");
  EXPECT_THROW(CsvWriter(path, {"a", "c"}, true), std::runtime_error);
}

TEST(CsvWriter, RefusesARowOfTheWrongLength) {
  CsvWriter csv(tempPath("x.csv"), {"a", "b"});
  EXPECT_THROW(csv.writeRow({1}), std::invalid_argument);
}
