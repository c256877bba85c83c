// A CSV file with a fixed header, one row per call, flushed per row so that a learning curve
// survives a crash and can be plotted while it grows.
#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace quadruped_common {

class CsvWriter {
 public:
  // Opens path for writing (truncating, or appending when append is true and the file exists
  // with the same header) and writes the header. Throws std::runtime_error naming path.
  CsvWriter(const std::string& path, std::vector<std::string> columns, bool append = false);

  // Writes one row; values.size() must equal the number of columns (std::invalid_argument).
  void writeRow(const std::vector<double>& values);

  const std::vector<std::string>& columns() const { return columns_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
};

}  // namespace quadruped_common
