// What the learner node's rostests share: its statistics as they arrive, its output files (the
// learning curve, the done marker) read back, and the in-process run with the same settings
// (quadruped_mpo's runExperiment, the Agent the node drives) to compare the graph with.
#pragma once

#include <gtest/gtest.h>
#include <quadruped_msgs/LearnerStatistics.h>
#include <ros/ros.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <memory>

#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/agent/checkpoint_config.h"
#include "quadruped_mpo/agent/config_file.h"
#include "quadruped_mpo/experiment/experiment.h"
#include "quadruped_symmetry/move_mirror.h"
#include "sim_client.h"

namespace quadruped_launch_test {

// The statistics the learner publishes, in order.
class StatisticsLog {
 public:
  StatisticsLog() { sub_ = nh_.subscribe("/statistics", 1000, &StatisticsLog::onStatistics, this); }
  const std::vector<quadruped_msgs::LearnerStatistics>& all() const { return all_; }
  // The first message of each episode count: the row published at that episode's end.
  std::vector<quadruped_msgs::LearnerStatistics> rows() const {
    std::vector<quadruped_msgs::LearnerStatistics> rows;
    for (const auto& m : all_) {
      if (m.episodes > 0 && (rows.empty() || m.episodes > rows.back().episodes)) rows.push_back(m);
    }
    return rows;
  }

 private:
  void onStatistics(const quadruped_msgs::LearnerStatistics::ConstPtr& msg) { all_.push_back(*msg); }
  ros::NodeHandle nh_;
  ros::Subscriber sub_;
  std::vector<quadruped_msgs::LearnerStatistics> all_;
};

inline bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

// The test node's ~dir parameter: where its .test puts the runs.
inline std::string testDir() {
  std::string value;
  ros::NodeHandle("~").getParam("dir", value);
  return value;
}

// The agent a checkpoint holds, built with the settings it was made with (checkpointConfig) and the
// model's mirror, and loaded: what the learner node was configured with, read from its own file.
inline std::unique_ptr<quadruped_mpo::Agent> loadAgent(const std::string& checkpoint) {
  const quadruped_mpo::AgentConfig config = quadruped_mpo::checkpointConfig(checkpoint);
  const quadruped_symmetry::SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror();
  auto agent = std::make_unique<quadruped_mpo::Agent>(config, quadruped_mpo::MpoMirror{mirror.observation, mirror.action});
  agent->load(checkpoint);
  return agent;
}

// Runs a program to its end; its exit status (-1 if it could not start).
inline int runProgram(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<std::string> copy = args;
    std::vector<char*> argv;
    for (std::string& s : copy) argv.push_back(&s[0]);
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// "key=value" lines (the done marker).
inline std::map<std::string, std::string> readKeyValues(const std::string& path) {
  std::map<std::string, std::string> values;
  std::istringstream lines(readText(path));
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) values[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return values;
}

// A CSV as its header and rows of fields (text, compared exactly).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
};

inline std::vector<std::string> splitFields(const std::string& line, char separator = ',') {
  std::vector<std::string> fields;
  std::stringstream parts(line);
  for (std::string field; std::getline(parts, field, separator);) fields.push_back(field);
  return fields;
}

inline Csv readCsv(const std::string& path) {
  Csv csv;
  std::istringstream lines(readText(path));
  std::string line;
  if (std::getline(lines, line)) csv.header = splitFields(line);
  while (std::getline(lines, line)) {
    if (!line.empty()) csv.rows.push_back(splitFields(line));
  }
  return csv;
}

// Counts the rows of two learning curves that differ in any column but the wall-clock rate, and
// describes the first difference in *why. Compares min(rows) rows.
inline int curveDifferences(const Csv& a, const Csv& b, std::string* why) {
  int count = 0;
  const int rate = a.column("gradient_steps_per_second");
  if (a.header != b.header) {
    *why = "headers differ";
    return 1;
  }
  for (size_t r = 0; r < std::min(a.rows.size(), b.rows.size()); ++r) {
    for (size_t c = 0; c < a.header.size(); ++c) {
      if (static_cast<int>(c) == rate) continue;
      const std::string& x = c < a.rows[r].size() ? a.rows[r][c] : "";
      const std::string& y = c < b.rows[r].size() ? b.rows[r][c] : "";
      if (x != y) {
        if (count == 0) *why = "row " + std::to_string(r + 1) + ", " + a.header[c] + ": " + x + " against " + y;
        ++count;
      }
    }
  }
  return count;
}

// The agent's part of a settings.yaml (its fields and condition: every line before run:, the
// driver's own settings): what both paths ran with.
inline std::string agentSettings(const std::string& settings_path) {
  const std::string text = readText(settings_path);
  return text.substr(0, text.find("\nrun:"));
}

// The in-process run that the graph's run must equal: the .test gives both the same settings,
// the learner's config file (~config, train.launch's config:=) and the graph's arguments
// (~condition, ~seed, ~episode_steps).
inline quadruped_mpo::ExperimentConfig inProcessConfig(const ros::NodeHandle& pnh, const std::string& output_dir,
                                                       std::int64_t environment_steps) {
  quadruped_mpo::ExperimentConfig config;
  std::string config_file, condition = "normal", mode = "lockstep";
  int seed = 0, episode_steps = 1000;
  pnh.getParam("config", config_file);
  pnh.getParam("condition", condition);
  pnh.getParam("mode", mode);
  pnh.getParam("seed", seed);
  pnh.getParam("episode_steps", episode_steps);
  if (!config_file.empty()) quadruped_mpo::applyConfigFile(config_file, &config.agent);
  config.agent.mpo.condition = quadruped_mpo::parseCondition(condition);
  config.agent.mpo.seed = static_cast<std::uint64_t>(seed);
  config.agent.schedule = quadruped_mpo::parseLearnerSchedule(mode);
  config.episode_steps = episode_steps;
  config.environment_step_budget = environment_steps;
  config.output_dir = output_dir;
  config.checkpoint_every_steps = 0;
  config.progress = false;
  return config;
}

// Waits for the learner's done marker in dir (it writes it last, before it exits).
inline bool waitForDone(const std::string& dir, double timeout) {
  return spinUntil([&] { return fileExists(dir + "/" + quadruped_mpo::RunFiles::kDone); }, timeout);
}

// Starts `rosrun quadruped_mpo learner_node <args>` under this test's master, in the background.
inline pid_t startLearner(const std::vector<std::string>& args) {
  std::vector<std::string> argv_strings{"rosrun", "quadruped_mpo", "learner_node"};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (std::string& s : argv_strings) argv.push_back(&s[0]);
    argv.push_back(nullptr);
    execvp("rosrun", argv.data());
    _exit(127);
  }
  return pid;
}

// Removes the run directory the .test gave this test node (~dir).
inline void removeRunDirectory() {
  std::string dir;
  if (ros::NodeHandle("~").getParam("dir", dir) && dir.rfind("/tmp/", 0) == 0) {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
}

}  // namespace quadruped_launch_test
