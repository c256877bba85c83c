#include "quadruped_common/csv_writer.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace quadruped_common {
namespace {

std::string joinHeader(const std::vector<std::string>& columns) {
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  return header;
}

std::string firstLineOf(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (in) std::getline(in, line);
  return line;
}

}  // namespace

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns, bool append)
    : path_(path), columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("CSV file '" + path + "' needs columns");
  const std::string header = joinHeader(columns_);
  const std::string existing = append ? firstLineOf(path) : std::string();
  if (append && !existing.empty() && existing != header) {
    throw std::runtime_error("CSV file '" + path + "' has the header '" + existing +
                             "', not the expected '" + header + "'");
  }
  const bool keep = append && !existing.empty();
  out_.open(path, keep ? std::ios::app : std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot open CSV file '" + path + "' for writing");
  if (!keep) out_ << header << '\n' << std::flush;
}

void CsvWriter::writeRow(const std::vector<double>& values) {
  if (values.size() != columns_.size()) {
    throw std::invalid_argument("CSV file '" + path_ + "' has " + std::to_string(columns_.size()) +
                                " columns, a row of " + std::to_string(values.size()) + " values was given");
  }
  char buffer[32];
  for (std::size_t i = 0; i < values.size(); ++i) {
    // %.9g keeps float32 values exact and integers without a decimal point.
    if (std::isnan(values[i])) {
      out_ << (i ? "," : "") << "nan";
      continue;
    }
    std::snprintf(buffer, sizeof(buffer), "%.9g", values[i]);
    out_ << (i ? "," : "") << buffer;
  }
  out_ << '\n' << std::flush;
  if (!out_) throw std::runtime_error("cannot write to CSV file '" + path_ + "'");
}

}  // namespace quadruped_common
