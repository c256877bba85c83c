// The README's training graph across two hosts, on one machine: two network namespaces that the
// test makes (a veth pair between them, 10.213.7.1 and 10.213.7.2, nothing routed elsewhere) stand
// for host A (master, learner, symmetry node and sim 0: train.launch remote_sims:=simb) and host B
// (a sim only: sim.launch ns:=simb), each with ROS_IP its own address and ROS_MASTER_URI A's.
// The test's own node sits on host B. It checks that the remote sim's steps reach the learner and
// the learner's actions come back: every step of simb after its resets answers an action of the
// learner's (lockstep: the sim steps only on an action for its step), simb runs whole episodes
// whose seeds the learner chose, refuses nothing, and the learner counts its steps. The test
// stops every process it started by its pid and deletes its namespaces; it is skipped, saying why,
// where network namespaces cannot be made (not root, no CAP_SYS_ADMIN, no iproute2).
// A plain gtest, not a rostest: rostest would start its master outside the namespaces.
#include <gtest/gtest.h>

#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/RefusedActions.h>
#include <ros/ros.h>

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "learner_test_helpers.h"

using namespace quadruped_launch_test;

namespace {

const char* kAddressA = "10.213.7.1";
const char* kAddressB = "10.213.7.2";
const int kEpisodeSteps = 50;
// Both sims share it; the learner starts only when both listen to its actions (see action_subscribers).
const int kBudget = 1500;

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string tail(const std::string& path, size_t characters = 4000) {
  const std::string text = readText(path);
  return text.size() > characters ? "..." + text.substr(text.size() - characters) : text;
}

// Runs a shell command, its output into log; returns the exit status.
int run(const std::string& command, const std::string& log) {
  const int status = std::system((command + " > " + shellQuote(log) + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void sleepSeconds(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

// A process this test started (fork + exec), output into log.
struct Process {
  std::string name, log;
  pid_t pid = -1;
  bool running() {
    if (pid <= 0) return false;
    if (::waitpid(pid, nullptr, WNOHANG) == pid) {
      pid = -1;
      return false;
    }
    return true;
  }
  // SIGINT (roslaunch and roscore stop their nodes), SIGKILL after 20 s.
  void stop() {
    if (pid <= 0) return;
    ::kill(pid, SIGINT);
    for (int i = 0; i < 200; ++i) {
      if (!running()) return;
      sleepSeconds(0.1);
    }
    std::printf("%s (pid %d) ignored SIGINT for 20 s: SIGKILL\n", name.c_str(), static_cast<int>(pid));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    pid = -1;
  }
};

Process spawn(const std::string& name, const std::vector<std::string>& argv, const std::string& log) {
  Process process{name, log, -1};
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, 0);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    std::perror(argv[0].c_str());
    ::_exit(127);
  }
  process.pid = pid;
  return process;
}

// What the test's node on host B hears: simb's steps and refusals, the learner's actions to simb.
class HostBWatch {
 public:
  HostBWatch() {
    steps_ = nh_.subscribe<quadruped_msgs::EnvStep>("/simb/step", 5000, [this](const quadruped_msgs::EnvStep::ConstPtr& m) {
      steps.push_back(m);
    });
    actions_ = nh_.subscribe<quadruped_msgs::Action>("/simb/action", 5000, [this](const quadruped_msgs::Action::ConstPtr& m) {
      actions.push_back(m);
    });
    sim0_steps_ = nh_.subscribe<quadruped_msgs::EnvStep>("/step", 5000, [this](const quadruped_msgs::EnvStep::ConstPtr& m) {
      sim0_stepped += m->step_index > 0;
    });
    // Sim 0's actions too: the learner waits for the same number of action listeners on every sim.
    sim0_actions_ = nh_.subscribe<quadruped_msgs::Action>("/action", 5000, [this](const quadruped_msgs::Action::ConstPtr&) {
      ++sim0_actions;
    });
    refused_ = nh_.subscribe<quadruped_msgs::RefusedActions>(
        "/simb/refused_actions", 10, [this](const quadruped_msgs::RefusedActions::ConstPtr& m) { refused = m; });
  }
  bool hearsTheSim() const { return steps_.getNumPublishers() > 0 && refused_.getNumPublishers() > 0; }
  bool hearsSim0() const { return sim0_steps_.getNumPublishers() > 0; }
  bool hearsTheLearner() const { return actions_.getNumPublishers() > 0; }
  std::vector<quadruped_msgs::EnvStep::ConstPtr> steps;
  std::vector<quadruped_msgs::Action::ConstPtr> actions;
  quadruped_msgs::RefusedActions::ConstPtr refused;
  int sim0_stepped = 0;  // steps of sim 0 (host A) after a reset
  int sim0_actions = 0;  // the learner's actions to sim 0

 private:
  ros::NodeHandle nh_;
  ros::Subscriber steps_, actions_, refused_, sim0_steps_, sim0_actions_;
};

// A node's XML-RPC URI as the master has it.
std::string nodeUri(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return "";
  return static_cast<std::string>(payload);
}

class LearnerTwoHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/learner_two_hosts_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    const std::string tag = std::to_string(::getpid());
    ns_a_ = "quadruped_a_" + tag;
    ns_b_ = "quadruped_b_" + tag;
    veth_a_ = "qva" + tag.substr(0, 10);  // interface names: 15 characters at most
    veth_b_ = "qvb" + tag.substr(0, 10);
  }

  // "" when both namespaces and the link between them are there; otherwise why not.
  std::string makeHosts() {
    if (::geteuid() != 0) return "network namespaces need root, and this test is not root";
    if (run("ip -V", dir_ + "/ip.log") != 0) return "no `ip` program (Debian package iproute2)";
    if (run("ip netns add " + ns_a_, dir_ + "/netns.log") != 0) {
      return "`ip netns add` failed: " + readText(dir_ + "/netns.log");
    }
    made_a_ = true;
    if (run("ip netns add " + ns_b_, dir_ + "/netns.log") != 0) return "`ip netns add` failed: " + readText(dir_ + "/netns.log");
    made_b_ = true;
    const std::string a = "ip -n " + ns_a_ + " ", b = "ip -n " + ns_b_ + " ";
    const std::vector<std::string> steps = {
        "ip link add " + veth_a_ + " type veth peer name " + veth_b_,
        "ip link set " + veth_a_ + " netns " + ns_a_,
        "ip link set " + veth_b_ + " netns " + ns_b_,
        a + "addr add " + kAddressA + "/24 dev " + veth_a_,
        b + "addr add " + kAddressB + "/24 dev " + veth_b_,
        a + "link set lo up", b + "link set lo up",
        a + "link set " + veth_a_ + " up", b + "link set " + veth_b_ + " up"};
    for (const std::string& step : steps) {
      if (run(step, dir_ + "/link.log") != 0) return "`" + step + "` failed: " + readText(dir_ + "/link.log");
    }
    return "";
  }

  // A ROS program on one host: `ip netns exec NS env ROS_IP=... ROS_MASTER_URI=... argv...`.
  size_t onHost(const std::string& name, const std::string& ns, const std::string& address,
                 const std::vector<std::string>& argv) {
    std::vector<std::string> full = {"ip", "netns", "exec", ns, "env", std::string("ROS_IP=") + address,
                                     "ROS_MASTER_URI=" + masterUri(), "ROS_HOME=" + dir_ + "/ros_home",
                                     "ROS_LOG_DIR=" + dir_ + "/ros_log"};
    full.insert(full.end(), argv.begin(), argv.end());
    processes_.push_back(spawn(name, full, dir_ + "/" + name + ".log"));
    return processes_.size() - 1;
  }

  std::string masterUri() const { return std::string("http://") + kAddressA + ":11311"; }

  void TearDown() override {
    // The processes, by their pids, the last started first; then anything they left behind in
    // the namespaces (nodes of a roslaunch that was killed), by the pids the namespaces hold.
    for (auto p = processes_.rbegin(); p != processes_.rend(); ++p) p->stop();
    if (ros::isStarted()) {
      ros::shutdown();
      ros::waitForShutdown();
    }
    if (root_ns_ >= 0) {
      ::setns(root_ns_, CLONE_NEWNET);  // this process back where it came from
      ::close(root_ns_);
      root_ns_ = -1;
    }
    for (const std::pair<bool, std::string>& ns : {std::make_pair(made_a_, ns_a_), std::make_pair(made_b_, ns_b_)}) {
      if (!ns.first) continue;
      std::istringstream pids(capturePids(ns.second));
      for (long pid; pids >> pid;) {
        if (pid == ::getpid()) continue;
        std::printf("left in %s: pid %ld, killed\n", ns.second.c_str(), pid);
        ::kill(static_cast<pid_t>(pid), SIGKILL);
      }
    }
    if (made_b_) run("ip netns delete " + ns_b_, dir_ + "/delete.log");
    if (made_a_) run("ip netns delete " + ns_a_, dir_ + "/delete.log");  // the veth pair goes with them
    if (!HasFailure()) std::system(("rm -rf " + shellQuote(dir_)).c_str());
    else std::printf("kept %s for inspection\n", dir_.c_str());
  }

  std::string capturePids(const std::string& ns) {
    const std::string log = dir_ + "/pids_" + ns + ".log";
    run("ip netns pids " + ns, log);
    return readText(log);
  }

  std::string logs() const {
    std::string out;
    for (const Process& p : processes_) out += "--- " + p.name + "\n" + tail(p.log) + "\n";
    return out;
  }

  std::string dir_, ns_a_, ns_b_, veth_a_, veth_b_;
  bool made_a_ = false, made_b_ = false;
  int root_ns_ = -1;
  std::vector<Process> processes_;
};

TEST_F(LearnerTwoHosts, ARemoteSimsStepsReachTheLearnerAndItsActionsComeBack) {
  const std::string why = makeHosts();
  if (!why.empty()) GTEST_SKIP() << "network namespaces cannot be made here: " << why;

  // Host A: the master.
  onHost("roscore", ns_a_, kAddressA, {"roscore", "-p", "11311"});

  // The test's node joins host B: this process enters B's namespace (before roscpp makes a
  // thread or a socket) and talks to the master at A's address over the veth pair only.
  root_ns_ = ::open("/proc/self/ns/net", O_RDONLY);
  ASSERT_GE(root_ns_, 0);
  const int b = ::open(("/run/netns/" + ns_b_).c_str(), O_RDONLY);
  ASSERT_GE(b, 0) << "/run/netns/" << ns_b_;
  ASSERT_EQ(::setns(b, CLONE_NEWNET), 0) << "setns into " << ns_b_;
  ::close(b);
  ::setenv("ROS_MASTER_URI", masterUri().c_str(), 1);
  ::setenv("ROS_IP", kAddressB, 1);
  ::unsetenv("ROS_HOSTNAME");
  int argc = 0;
  ros::init(argc, nullptr, "learner_two_hosts_watch", ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
  for (int i = 0; i < 300 && !ros::master::check(); ++i) sleepSeconds(0.1);
  ASSERT_TRUE(ros::master::check()) << "no master at " << masterUri() << " from host B\n" << logs();
  HostBWatch watch;

  // Host B: the sim, as the README has it; heard here before the learner starts.
  onHost("sim_b", ns_b_, kAddressB,
         {"roslaunch", "--wait", "quadruped_launch", "sim.launch", "ns:=simb", "frame_prefix:=simb/", "publish_clock:=false",
          "episode_steps:=" + std::to_string(kEpisodeSteps), "publish_rate:=10"});
  ASSERT_TRUE(spinUntil([&] { return watch.hearsTheSim(); }, 60.0)) << "simb not heard on host B\n" << logs();

  // Host A: train.launch with simb as a remote sim (sim 0 heard here once it is up: see below); it ends when the budget is reached.
  const std::string out = dir_ + "/run";
  const size_t train = onHost("train_a", ns_a_, kAddressA,
                         {"roslaunch", "--wait", "quadruped_launch", "train.launch", "remote_sims:=simb",
                          "max_environment_steps:=" + std::to_string(kBudget), "episode_steps:=" + std::to_string(kEpisodeSteps),
                          "condition:=augmented", "batch:=16", "policy_layers:=16", "critic_layers:=16",
                          "min_replay_size:=50", "evaluation_interval:=0", "statistics_period:=0", "publish_rate:=10",
                          "wait_for_subscribers:=1", "action_subscribers:=2",
                          "output_dir:=" + out});
  // The learner holds its start until the statistics have a listener: sim 0 is heard here first,
  // so that none of its steps goes by unheard. It also holds it until two listen to each sim's
  // actions: the sim and this test's watch. With one, the watch alone let it start before simb had
  // joined, and simb waited for a first action that had gone out before its subscription
  // connected, while sim 0 ran the whole budget in less than the 10 s before an answer is sent
  // again (simb 0 steps).
  ASSERT_TRUE(spinUntil([&] { return watch.hearsSim0(); }, 60.0)) << "sim 0 not heard on host B\n" << logs();
  StatisticsLog statistics;
  ASSERT_TRUE(spinUntil([&] { return fileExists(out + "/done"); }, 120.0)) << "the learner wrote no done marker\n" << logs();
  // The learner's last actions and simb's last steps still on their way.
  spinFor(1.0);

  // The graph: the learner on host A, the remote sim on host B (their addresses as ROS_IP).
  EXPECT_NE(nodeUri("/simb/sim").find(std::string("//") + kAddressB + ":"), std::string::npos) << nodeUri("/simb/sim");
  const std::map<std::string, std::string> done = readKeyValues(out + "/done");
  ASSERT_TRUE(done.count("environment_steps")) << readText(out + "/done");

  // simb's steps reached the learner and its actions came back: in lockstep every step after a
  // reset is the answer to an action the learner sent for the step before it, and every action
  // the learner sent answers a step simb published.
  ASSERT_FALSE(watch.steps.empty()) << logs();
  std::set<std::pair<uint64_t, uint32_t>> published, answered;
  int stepped = 0, episodes = 0;
  std::set<uint64_t> seeds;
  for (const auto& step : watch.steps) {
    published.insert({step->episode_id, step->step_index});
    if (step->step_index > 0) ++stepped;
    if (step->last) ++episodes;
    if (step->first) seeds.insert(step->seed);
  }
  for (const auto& action : watch.actions) {
    EXPECT_TRUE(published.count({action->episode_id, action->step_index}))
        << "an action for a step simb never published: episode " << action->episode_id << " step " << action->step_index;
    answered.insert({action->episode_id, action->step_index});
  }
  for (const auto& step : watch.steps) {
    if (step->step_index > 0) {
      EXPECT_TRUE(answered.count({step->episode_id, step->step_index - 1}))
          << "simb stepped to " << step->step_index << " of episode " << step->episode_id << " without the learner's action";
    }
  }
  EXPECT_GE(stepped, kEpisodeSteps) << "simb ran less than an episode";
  EXPECT_GE(episodes, 1) << "simb finished no episode";
  EXPECT_GE(seeds.size(), 1u);
  EXPECT_GT(watch.sim0_actions, 0) << "no action of the learner to sim 0 heard on host B";
  EXPECT_FALSE(statistics.all().empty()) << "no statistics of the learner heard on host B";
  ASSERT_TRUE(watch.refused) << "simb's refusal count not heard";
  EXPECT_EQ(watch.refused->count, 0u) << "simb refused actions";

  // The learner counted them: its env steps are sim 0's and simb's together (less the last step
  // of each that the learner, stopping at its budget, may not have waited for).
  const int steps = std::stoi(done.at("environment_steps"));
  std::printf("learner: %d env steps; heard on host B: simb %d steps (%d episodes), sim 0 %d steps\n", steps, stepped,
              episodes, watch.sim0_stepped);
  EXPECT_GE(steps, kBudget);
  EXPECT_LT(steps, kBudget + 2 * kEpisodeSteps);
  EXPECT_EQ(done.at("replay_size"), done.at("environment_steps"));
  EXPECT_LE(steps, stepped + watch.sim0_stepped);
  EXPECT_GE(steps, stepped + watch.sim0_stepped - 2);

  // train.launch ends on its own with the learner (required).
  EXPECT_TRUE(spinUntil([&] { return !processes_[train].running(); }, 60.0)) << logs();
}

}  // namespace
