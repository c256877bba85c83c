// Replays a libFuzzer corpus directory through a fuzz target's entry point without libFuzzer, so
// that every seed and every crash the fuzzers found is a regression test of the normal suite.
// Header-only and gtest-free: the packages' corpus tests (test/test_fuzz_*_corpus.cpp) call it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadruped_fuzz {

using FuzzTarget = int (*)(const std::uint8_t* data, std::size_t size);

// The regular files of dir, sorted by name. Throws std::runtime_error naming dir when it is missing.
inline std::vector<std::string> corpusFiles(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) throw std::runtime_error("fuzz corpus " + dir + " is not a directory");
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Runs target on every file of dir (a crash or a sanitizer report ends the process, as under
// libFuzzer); returns the number of files run. Throws std::runtime_error naming an unreadable file.
inline std::size_t replayCorpus(const std::string& dir, FuzzTarget target) {
  const std::vector<std::string> files = corpusFiles(dir);
  for (const std::string& path : files) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("fuzz corpus file " + path + " cannot be read");
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // A copy of exactly the file's size: reads past its end are caught by AddressSanitizer.
    std::vector<std::uint8_t> input(bytes.begin(), bytes.end());
    target(input.empty() ? nullptr : input.data(), input.size());
  }
  return files.size();
}

}  // namespace quadruped_fuzz
