// Shell and file helpers shared by the study tests, which drive the study's executables
// (run_study.py, train_move, the analysis scripts) through sh and read back what they wrote.
#pragma once

#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace quadruped_mpo_study_test {

// text, single-quoted for sh.
inline std::string shellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs a command (matplotlib without a display), its output into log; returns the exit status,
// -1 when it was killed by a signal.
inline int run(const std::string& command, const std::string& log) {
  const int status = std::system(("MPLBACKEND=Agg " + command + " > " + shellQuote(log) + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline bool exists(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0;
}

// A file's text, "" when it is not there.
inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace quadruped_mpo_study_test
