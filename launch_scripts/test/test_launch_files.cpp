// The suite as a ROS user reads it, without a master: each node's --help, each launch file's
// arguments as `roslaunch --ros-args` documents them, and what the launch files refuse or pass on
// (roslaunch --dump-params and --nodes load a file without starting anything).
#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "shell_command.h"

namespace {

using quadruped_launch_test::runShell;
using quadruped_launch_test::ShellResult;

// A master nobody runs: a node that contacted it would hang or fail, not print its help.
const std::string kNoMaster = "ROS_MASTER_URI=http://127.0.0.1:9 ";

struct NodeHelpCase {
  std::string binary;
  std::vector<std::string> params;
};

void expectHelp(const NodeHelpCase& c, const std::string& flag) {
  const ShellResult r = runShell(kNoMaster + "timeout 20 " + c.binary + " " + flag);
  EXPECT_EQ(r.status, 0) << c.binary << " " << flag << ":\n" << r.output;
  EXPECT_EQ(r.output.rfind("usage: rosrun ", 0), 0u) << r.output;
  for (const std::string& p : c.params) {
    EXPECT_NE(r.output.find("~" + p + " ("), std::string::npos) << c.binary << " --help does not list ~" << p;
  }
}

TEST(NodeHelp, EachNodePrintsItsParametersAndExitsWithoutAMaster) {
  const std::string lib = QUADRUPED_DEVEL_LIB;
  const std::vector<NodeHelpCase> cases = {
      {lib + "/quadruped_sim/sim_node",
       {"task", "seed", "model", "urdf", "mode", "action_space", "pace", "episode_steps", "publish_rate",
        "publish_clock", "publish_robot", "idle_rate", "clock_runs_while_paused", "world_frame", "base_frame",
        "frame_prefix", "wait_for_subscribers"}},
      {lib + "/quadruped_sim/lockstep_driver",
       {"seed", "steps", "action_low", "action_high", "wait_for_subscribers", "max_rate", "shutdown_when_done"}},
      {lib + "/quadruped_symmetry/symmetry_node",
       {"robot_description_param", "model_path", "world_frame", "base_frame", "source_prefix", "mirrored_prefix",
        "offset_y", "twin_clearance", "tf_rate", "publish_twin"}},
      {lib + "/quadruped_mpo/learner_node",
       {"preset", "condition", "mode", "sim_namespaces", "mirror_map_topic", "use_mirror", "checkpoint_dir",
        "csv_path", "resume", "overwrite", "checkpoint_every_steps", "max_environment_steps", "max_gradient_steps",
        "learning", "statistics_period", "threads", "matmul_precision", "wait_for_subscribers", "action_subscribers",
        "answer_timeout", "shutdown_grace", "record_bag", "record_topics"}},
      {lib + "/quadruped_mpo/policy_player", {"checkpoint", "task", "episodes", "sim_namespace"}},
  };
  for (const NodeHelpCase& c : cases) {
    expectHelp(c, "--help");
    expectHelp(c, "-h");
  }
  // The defaults are printed, not only the names.
  const ShellResult sim = runShell(kNoMaster + lib + "/quadruped_sim/sim_node --help");
  EXPECT_NE(sim.output.find("~mode (lockstep)"), std::string::npos) << sim.output;
  EXPECT_NE(sim.output.find("~task (walk)"), std::string::npos) << sim.output;
  // The learner's node parameters, then the agent's hyper-parameters with theirs.
  const ShellResult learner = runShell(kNoMaster + lib + "/quadruped_mpo/learner_node --help");
  EXPECT_NE(learner.output.find("~condition (normal)"), std::string::npos) << learner.output;
  EXPECT_NE(learner.output.find("  ~batch_size "), std::string::npos) << learner.output;
  EXPECT_LT(learner.output.find("~record_topics ("), learner.output.find("  ~batch_size ")) << learner.output;
}

std::vector<std::string> launchFiles() {
  std::vector<std::string> files;
  DIR* dir = ::opendir(QUADRUPED_LAUNCH_DIR);
  if (!dir) return files;
  while (dirent* e = ::readdir(dir)) {
    const std::string name = e->d_name;
    if (name.size() > 7 && name.compare(name.size() - 7, 7, ".launch") == 0) files.push_back(name);
  }
  ::closedir(dir);
  std::sort(files.begin(), files.end());
  return files;
}

TEST(LaunchFiles, EveryArgumentIsDocumentedAndNoneLooksRequired) {
  const std::vector<std::string> files = launchFiles();
  ASSERT_GE(files.size(), 4u) << "no launch files in " << QUADRUPED_LAUNCH_DIR;
  int checked = 0;
  for (const std::string& f : files) {
    const ShellResult r = runShell("roslaunch --ros-args quadruped_launch " + f);
    EXPECT_EQ(r.status, 0) << f << ":\n" << r.output;
    EXPECT_EQ(r.output.find("undocumented"), std::string::npos) << f << ":\n" << r.output;
    EXPECT_EQ(r.output.find("Required Arguments"), std::string::npos) << f << ":\n" << r.output;
    EXPECT_NE(r.output.find("Optional Arguments"), std::string::npos) << f << ":\n" << r.output;
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

// The arguments a user gives train.launch and learner.launch (those with a default): the graph's
// and the run's. Everything else the learner takes comes from config:=, so no hyper-parameter is
// declared in a launch file beside its field table.
TEST(LaunchFiles, TrainAndLearnerTakeOnlyTheGraphsArguments) {
  const std::map<std::string, std::set<std::string>> expected{
      {"train.launch",
       {"task", "seed", "condition", "mode", "pace", "rviz", "visual", "num_sims", "remote_sims", "episode_steps",
        "action_space", "publish_rate", "max_environment_steps", "output_dir", "resume", "overwrite", "required",
        "record", "bag", "record_viz", "config"}},
      {"learner.launch",
       {"seed", "condition", "mode", "sim_namespaces", "max_environment_steps", "output_dir", "resume", "overwrite",
        "required", "record_bag", "record_topics", "config"}},
  };
  for (const auto& [file, names] : expected) {
    std::ifstream in(std::string(QUADRUPED_LAUNCH_DIR) + "/" + file);
    ASSERT_TRUE(in) << file;
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::set<std::string> found;
    const std::regex argument("<arg name=\"([a-z_]+)\" default=");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), argument); it != std::sregex_iterator(); ++it) {
      found.insert((*it)[1]);
    }
    EXPECT_EQ(found, names) << file;
  }
}

TEST(LaunchFiles, TrainRefusesAnUnsupportedNumberOfSimsByName) {
  for (const std::string n : {"0", "5", "two"}) {
    const ShellResult r = runShell(kNoMaster + "timeout 60 roslaunch quadruped_launch train.launch num_sims:=" + n);
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("num_sims:=" + n + " is not supported: train.launch starts 1 to 4 sims"), std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("started roslaunch server"), std::string::npos) << "it started: " << r.output;
    // One line: no Python message (int()'s), no tag XML.
    EXPECT_EQ(r.output.find("invalid literal"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("xml is"), std::string::npos) << r.output;
    const ShellResult nodes = runShell("roslaunch --nodes quadruped_launch train.launch num_sims:=" + n);
    EXPECT_NE(nodes.status, 0) << nodes.output;
    EXPECT_NE(nodes.output.find("num_sims:=" + n + " is not supported"), std::string::npos) << nodes.output;
    EXPECT_EQ(nodes.output.find("xml is"), std::string::npos) << nodes.output;
  }
  for (const std::string n : {"1", "4"}) {
    const ShellResult r = runShell("roslaunch --nodes quadruped_launch train.launch num_sims:=" + n);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("/learner"), std::string::npos) << r.output;
  }
}

TEST(LaunchFiles, TrainPassesAConfigFileToTheLearnersPrivateNamespace) {
  const std::string path = ::testing::TempDir() + "quadruped_train_config.yaml";
  {
    std::ofstream out(path);
    out << "num_samples: 7\nepsilon: 0.125\n";
  }
  const ShellResult r = runShell("roslaunch --dump-params quadruped_launch train.launch config:=" + path);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("/learner/num_samples: 7"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/learner/epsilon: 0.125"), std::string::npos) << r.output;
  std::remove(path.c_str());
}

std::string param(const std::string& dump, const std::string& name) {
  const size_t at = dump.find(name + ": ");
  if (at == std::string::npos) return "(unset)";
  const size_t begin = at + name.size() + 2;
  return dump.substr(begin, dump.find('\n', begin) - begin);
}

TEST(LaunchFiles, TrainAndLearnerShareTheLearnersDefaults) {
  const ShellResult train = runShell("roslaunch --dump-params quadruped_launch train.launch");
  const ShellResult learner = runShell("roslaunch --dump-params quadruped_launch learner.launch");
  ASSERT_EQ(train.status, 0) << train.output;
  ASSERT_EQ(learner.status, 0) << learner.output;
  for (const std::string name : {"condition", "seed", "mode", "resume", "sim_namespaces", "max_environment_steps"}) {
    if (name == "max_environment_steps") continue;  // train.launch's default is a short run
    EXPECT_EQ(param(train.output, "/learner/" + name), param(learner.output, "/learner/" + name)) << name;
  }
  EXPECT_EQ(param(train.output, "/learner/condition"), "normal");
  // The learner's other parameters keep the node's own defaults (train_move's): no launch file
  // sets them; config:= does.
  for (const std::string name : {"batch_size", "policy_layers", "critic_layers", "policy_learning_rate",
                                 "evaluation_interval", "evaluation_episodes", "epsilon_mean", "num_samples",
                                 "preset", "checkpoint_every_steps", "threads", "matmul_precision",
                                 "statistics_period", "learning"}) {
    EXPECT_EQ(param(train.output, "/learner/" + name), "(unset)") << name;
    EXPECT_EQ(param(learner.output, "/learner/" + name), "(unset)") << name;
  }
  // train_move's defaults are the same (its --help prints each default in parentheses).
  const ShellResult help = runShell(std::string(QUADRUPED_DEVEL_LIB) + "/quadruped_mpo/train_move --help");
  const auto line = [&](const std::string& option) {
    const size_t at = help.output.find("\n  " + option + " ");
    return at == std::string::npos ? std::string() : help.output.substr(at + 1, help.output.find('\n', at + 1) - at - 1);
  };
  const auto ends = [](const std::string& text, const std::string& tail) {
    return text.size() >= tail.size() && text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
  };
  EXPECT_TRUE(ends(line("--condition"), "(" + param(learner.output, "/learner/condition") + ")")) << line("--condition");
  EXPECT_TRUE(ends(line("--seed"), "(" + param(learner.output, "/learner/seed") + ")")) << line("--seed");
}

TEST(LaunchFiles, TheDefaultOutputIsUnderRosHome) {
  // ROS_HOME when set (and not empty), else ~/.ros: the training run, its bag and record.launch's bag.
  const std::string ros_home = ::testing::TempDir() + "quadruped_ros_home";
  const std::string home = ::testing::TempDir() + "quadruped_home";
  for (const auto& [env, expected] : {std::make_pair("ROS_HOME=" + ros_home, ros_home),
                                      std::make_pair("ROS_HOME= HOME=" + home, home + "/.ros"),
                                      std::make_pair("env -u ROS_HOME HOME=" + home, home + "/.ros")}) {
    for (const std::string file : {"train.launch", "learner.launch"}) {
      const ShellResult r = runShell(env + " roslaunch --dump-params quadruped_launch " + file);
      ASSERT_EQ(r.status, 0) << env << " " << file << ":\n" << r.output;
      EXPECT_EQ(param(r.output, "/learner/checkpoint_dir"), expected + "/quadruped_train") << env << " " << file;
    }
    const ShellResult train = runShell(env + " roslaunch --dump-params quadruped_launch train.launch record:=true");
    EXPECT_EQ(param(train.output, "/learner/record_bag"), expected + "/quadruped_train/training.bag") << env;
    const ShellResult record = runShell(env + " roslaunch --args /record quadruped_launch record.launch");
    EXPECT_EQ(record.status, 0) << record.output;
    EXPECT_NE(record.output.find("-O " + expected + "/quadruped_sim.bag "), std::string::npos) << env << ":\n"
                                                                                              << record.output;
  }
}

TEST(LaunchFiles, PlayWithRvizDrawsTheTwinBesideTheRobot) {
  // rviz:=true: the symmetry node publishing the twin, its robot_state_publisher and rviz on both
  // robots (mirror.rviz), one rviz only; without rviz none of them.
  const ShellResult nodes = runShell("roslaunch --nodes quadruped_launch play.launch rviz:=true checkpoint:=/tmp/c.bin");
  ASSERT_EQ(nodes.status, 0) << nodes.output;
  for (const char* node : {"/symmetry", "/mirrored_state_publisher", "/rviz_mirror", "/robot_state_publisher"}) {
    EXPECT_NE(nodes.output.find(std::string(node) + "\n"), std::string::npos) << node << " in:\n" << nodes.output;
  }
  EXPECT_EQ(nodes.output.find("/rviz\n"), std::string::npos) << "a second rviz:\n" << nodes.output;
  const ShellResult params =
      runShell("roslaunch --dump-params quadruped_launch play.launch rviz:=true checkpoint:=/tmp/c.bin offset_y:=2.5");
  ASSERT_EQ(params.status, 0) << params.output;
  EXPECT_EQ(param(params.output, "/symmetry/publish_twin"), "true");
  EXPECT_EQ(param(params.output, "/symmetry/offset_y"), "2.5");
  const ShellResult headless = runShell("roslaunch --nodes quadruped_launch play.launch checkpoint:=/tmp/c.bin");
  ASSERT_EQ(headless.status, 0) << headless.output;
  EXPECT_EQ(headless.output.find("symmetry"), std::string::npos) << headless.output;
  EXPECT_EQ(headless.output.find("rviz"), std::string::npos) << headless.output;
}

TEST(LaunchFiles, HeadlessTrainingStartsNoVisualPart) {
  const ShellResult headless = runShell("roslaunch --nodes quadruped_launch train.launch num_sims:=2");
  ASSERT_EQ(headless.status, 0) << headless.output;
  EXPECT_EQ(headless.output.find("state_publisher"), std::string::npos) << headless.output;
  const ShellResult params = runShell("roslaunch --dump-params quadruped_launch train.launch num_sims:=2");
  EXPECT_EQ(param(params.output, "/sim/publish_robot"), "false");
  EXPECT_EQ(param(params.output, "/sim1/sim/publish_robot"), "false");
  EXPECT_EQ(param(params.output, "/symmetry/publish_twin"), "false");

  const ShellResult visual = runShell("roslaunch --nodes quadruped_launch train.launch num_sims:=2 visual:=true");
  ASSERT_EQ(visual.status, 0) << visual.output;
  EXPECT_NE(visual.output.find("/robot_state_publisher"), std::string::npos) << visual.output;
  EXPECT_NE(visual.output.find("/sim1/robot_state_publisher"), std::string::npos) << visual.output;
  EXPECT_NE(visual.output.find("/mirrored_state_publisher"), std::string::npos) << visual.output;
  const ShellResult visual_params =
      runShell("roslaunch --dump-params quadruped_launch train.launch num_sims:=2 rviz:=true");
  EXPECT_EQ(param(visual_params.output, "/sim/publish_robot"), "true");
  EXPECT_EQ(param(visual_params.output, "/symmetry/publish_twin"), "true");
}

}  // namespace

namespace {

TEST(Packages, CatkinLintFindsNoProblems) {
  if (runShell("command -v catkin_lint").status != 0) GTEST_SKIP() << "catkin_lint is not installed (catkin-lint)";
  const ShellResult r = runShell("catkin_lint " + std::string(QUADRUPED_SOURCE_ROOT));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("found 0 problems"), std::string::npos) << r.output;
}

}  // namespace

namespace {

// A training graph on a master of its own (a port of this process's, so that runs side by side
// do not share a master), its output in dir.
std::string trainCommand(const std::string& launcher, const std::string& dir, const std::string& args) {
  const std::string port = std::to_string(20000 + ::getpid() % 10000);
  return "ROS_MASTER_URI=http://localhost:" + port + " timeout 240 " + launcher + " -p " + port +
         " quadruped_launch train.launch output_dir:=" + dir + " " + args;
}

TEST(LaunchFiles, RoslaunchCheckedExitsNonZeroWhenTheLearnerFails) {
  const std::string dir = ::testing::TempDir() + "quadruped_roslaunch_checked";
  runShell("rm -rf " + dir);
  const std::string checked = "rosrun quadruped_launch roslaunch_checked.py";
  runShell("mkdir -p " + dir);
  // A bad learner parameter in the config file: the learner ends at start-up, and with it
  // (required) the launch.
  std::ofstream(dir + "/bad.yaml") << "batch_size: -5\n";
  const std::string bad = "config:=" + dir + "/bad.yaml";
  const ShellResult failed = runShell(trainCommand(checked, dir + "/failed", bad));
  EXPECT_EQ(failed.status, 1) << failed.output;
  EXPECT_NE(failed.output.find("parameter ~batch_size = -5 is invalid"), std::string::npos) << failed.output;
  EXPECT_EQ(failed.output.find("MpoConfig"), std::string::npos) << failed.output;
  EXPECT_NE(failed.output.find("roslaunch_checked: node learner"), std::string::npos) << failed.output;
  // Plain roslaunch says 0 for the same run: why the wrapper exists.
  const ShellResult plain = runShell(trainCommand("roslaunch", dir + "/plain", bad));
  EXPECT_EQ(plain.status, 0) << plain.output;
  // A run that reaches its budget: 0, though roslaunch then stops every other node.
  std::ofstream(dir + "/no_evaluation.yaml") << "evaluation_interval: 0\n";
  const std::string short_run = "max_environment_steps:=200 episode_steps:=100 config:=" + dir + "/no_evaluation.yaml";
  const ShellResult ok = runShell(trainCommand(checked, dir + "/ok", short_run));
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_EQ(runShell("grep -q '^reason=the budget was reached' " + dir + "/ok/done").status, 0) << ok.output;
  // Each node says in one INFO line what it was given; each parameter's value is DEBUG only.
  EXPECT_EQ(ok.output.find(": param ~"), std::string::npos) << ok.output;
  for (const std::string node : {"sim_node", "symmetry_node", "learner"}) {
    EXPECT_NE(ok.output.find(node + ": "), std::string::npos) << node << ":\n" << ok.output;
    EXPECT_NE(ok.output.find(" parameters, "), std::string::npos) << ok.output;
  }
  EXPECT_NE(ok.output.find("~max_environment_steps = 200"), std::string::npos) << ok.output;
  // Into the same directory again: refused, naming the run and how to resume or replace it.
  const ShellResult again = runShell(trainCommand(checked, dir + "/ok", short_run));
  EXPECT_EQ(again.status, 1) << again.output;
  EXPECT_NE(again.output.find("already holds a run"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("resume:=auto"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("overwrite:=true"), std::string::npos) << again.output;
  EXPECT_EQ(runShell("grep -q '^reason=the budget was reached' " + dir + "/ok/done").status, 0) << "the run was changed";
  runShell("rm -rf " + dir);
}

}  // namespace
