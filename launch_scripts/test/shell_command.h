// Runs a shell command as a user would type it (rostopic, rosservice, roslaunch, a node's --help)
// and returns its exit status and its output (stdout and stderr together), for the tests of the
// command-line side of the suite.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace quadruped_launch_test {

struct ShellResult {
  int status = -1;  // the exit status; -1 when killed by a signal or not started
  std::string output;
};

inline ShellResult runShell(const std::string& command) {
  ShellResult result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;) result.output.append(buffer, n);
  const int status = ::pclose(pipe);
  if (WIFEXITED(status)) result.status = WEXITSTATUS(status);
  return result;
}

// command, quoted for sh -c (single quotes).
inline std::string shellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace quadruped_launch_test
