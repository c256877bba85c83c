// Two hosts on one machine for the graph tests that cross a network: two network namespaces that
// the fixture makes, joined by a veth pair (PREFIX.1 for A, PREFIX.2 for B, nothing routed
// elsewhere; or two TUN devices joined by lossy_link.py, a relay that can lose and delay packets),
// each program started in one of them with ROS_IP its own address and ROS_MASTER_URI A's. The test's own process can join host B (setns before roscpp makes a thread or a socket).
// The fixture stops every process it started by its pid, then kills by pid what the namespaces
// still hold, and deletes the namespaces (the veth pair goes with them). makeHosts() says why
// namespaces cannot be made here (not root, no CAP_SYS_ADMIN, no iproute2) for a GTEST_SKIP.
#pragma once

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
#include <memory>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "learner_test_helpers.h"

namespace quadruped_launch_test {

inline std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline std::string tail(const std::string& path, size_t characters = 4000) {
  const std::string text = readText(path);
  return text.size() > characters ? "..." + text.substr(text.size() - characters) : text;
}

// Runs a shell command, its output into log; returns the exit status.
inline int runShell(const std::string& command, const std::string& log) {
  const int status = std::system((command + " > " + shellQuote(log) + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline void sleepSeconds(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

// The learner config (config:=) of host A's train.launch in these tests: a tiny learner, no
// evaluation, its start held until the statistics and each sim's actions have their listeners (the
// sim and the test's watch). 8 gradient steps per env step pace the sims to a few hundred steps a
// second, so that a fault set mid-episode falls in one. A test appends its own lines.
inline const char* const kTwoHostsLearnerSettings =
    "learner_steps_per_env_step: 8\nbatch_size: 16\npolicy_layers: [16]\ncritic_layers: [16]\n"
    "min_replay_size: 50\nevaluation_interval: 0\nwait_for_subscribers: 1\naction_subscribers: 2\n";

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
  // sig (SIGINT: roslaunch and roscore stop their nodes), SIGKILL after 20 s.
  void stop(int sig = SIGINT) {
    if (pid <= 0) return;
    ::kill(pid, sig);
    for (int i = 0; i < 200; ++i) {
      if (!running()) return;
      sleepSeconds(0.1);
    }
    std::printf("%s (pid %d) ignored signal %d for 20 s: SIGKILL\n", name.c_str(), static_cast<int>(pid), sig);
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    pid = -1;
  }
};

inline Process spawn(const std::string& name, const std::vector<std::string>& argv, const std::string& log) {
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

// A node's XML-RPC URI as the master has it.
inline std::string nodeUri(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return "";
  return static_cast<std::string>(payload);
}

// stdout line-buffered from before main: each line a test prints is out at once, also when the
// test is killed (a timeout) before it ends.
inline const bool kLineBufferedStdout = std::setvbuf(stdout, nullptr, _IOLBF, 0) == 0;

inline double wallNow() { return ros::WallTime::now().toSec(); }

// What the test's node on host B hears: simb's steps and refusals, the learner's actions to simb
// (each with its arrival time, wall seconds), sim 0's steps and the learner's actions to it.
class HostBWatch {
 public:
  HostBWatch() {
    steps_ = nh_.subscribe<quadruped_msgs::EnvStep>("/simb/step", 5000, [this](const quadruped_msgs::EnvStep::ConstPtr& m) {
      steps.push_back(m);
      step_times.push_back(wallNow());
    });
    actions_ = nh_.subscribe<quadruped_msgs::Action>("/simb/action", 5000, [this](const quadruped_msgs::Action::ConstPtr& m) {
      actions.push_back(m);
      action_times.push_back(wallNow());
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
  std::vector<double> step_times;
  std::vector<quadruped_msgs::Action::ConstPtr> actions;
  std::vector<double> action_times;
  quadruped_msgs::RefusedActions::ConstPtr refused;
  int sim0_stepped = 0;  // steps of sim 0 (host A) after a reset
  int sim0_actions = 0;  // the learner's actions to sim 0

 private:
  ros::NodeHandle nh_;
  ros::Subscriber steps_, actions_, refused_, sim0_steps_, sim0_actions_;
};

class TwoHosts : public ::testing::Test {
 protected:
  // prefix: the first three numbers of the hosts' addresses; tag: the start of the namespaces'
  // and interfaces' names (with this process's pid, so that tests can run side by side).
  TwoHosts(const std::string& prefix, const std::string& tag)
      : address_a_(prefix + ".1"), address_b_(prefix + ".2"), tag_(tag) {}

  void SetUp() override {
    std::string pattern_text = "/tmp/" + tag_ + "_XXXXXX";
    std::vector<char> pattern(pattern_text.begin(), pattern_text.end());
    pattern.push_back('\0');
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern.data();
    const std::string pid = std::to_string(::getpid());
    ns_a_ = tag_ + "_a_" + pid;
    ns_b_ = tag_ + "_b_" + pid;
    veth_a_ = tag_.substr(0, 2) + "a" + pid.substr(0, 10);  // interface names: 15 characters at most
    veth_b_ = tag_.substr(0, 2) + "b" + pid.substr(0, 10);
  }

  // "" when both namespaces and the link between them are there; otherwise why not. The link is
  // a veth pair, or with lossy_link (the path of lossy_link.py) two TUN devices joined by that
  // relay, which loses and delays packets after a SIGUSR1 to it (processes_[relay_]): the
  // kernel's netem where the kernel has none.
  std::string makeHosts(const std::string& lossy_link = "") {
    if (::geteuid() != 0) return "network namespaces need root, and this test is not root";
    if (runShell("ip -V", dir_ + "/ip.log") != 0) return "no `ip` program (Debian package iproute2)";
    if (runShell("ip netns add " + ns_a_, dir_ + "/netns.log") != 0) {
      return "`ip netns add` failed: " + readText(dir_ + "/netns.log");
    }
    made_a_ = true;
    if (runShell("ip netns add " + ns_b_, dir_ + "/netns.log") != 0) {
      return "`ip netns add` failed: " + readText(dir_ + "/netns.log");
    }
    made_b_ = true;
    const std::string a = "ip -n " + ns_a_ + " ", b = "ip -n " + ns_b_ + " ";
    if (!lossy_link.empty()) {
      const std::vector<std::string> steps = {
          a + "tuntap add dev " + veth_a_ + " mode tun", b + "tuntap add dev " + veth_b_ + " mode tun",
          a + "addr add " + address_a_ + " peer " + address_b_ + " dev " + veth_a_,
          b + "addr add " + address_b_ + " peer " + address_a_ + " dev " + veth_b_,
          a + "link set lo up", b + "link set lo up",
          a + "link set " + veth_a_ + " up", b + "link set " + veth_b_ + " up"};
      for (const std::string& step : steps) {
        if (!shell(step)) return "`" + step + "` failed: " + readText(dir_ + "/shell.log");
      }
      processes_.push_back(spawn("lossy_link", {"/usr/bin/python3", lossy_link, "/run/netns/" + ns_a_, veth_a_,
                                                "/run/netns/" + ns_b_, veth_b_}, dir_ + "/lossy_link.log"));
      relay_ = processes_.size() - 1;
      has_relay_ = true;
      for (int i = 0; i < 100 && readText(dir_ + "/lossy_link.log").find("ready") == std::string::npos; ++i) {
        sleepSeconds(0.05);
      }
      if (readText(dir_ + "/lossy_link.log").find("ready") == std::string::npos) {
        return "lossy_link.py did not start: " + readText(dir_ + "/lossy_link.log");
      }
      return "";
    }
    const std::vector<std::string> steps = {
        "ip link add " + veth_a_ + " type veth peer name " + veth_b_,
        "ip link set " + veth_a_ + " netns " + ns_a_,
        "ip link set " + veth_b_ + " netns " + ns_b_,
        a + "addr add " + address_a_ + "/24 dev " + veth_a_,
        b + "addr add " + address_b_ + "/24 dev " + veth_b_,
        a + "link set lo up", b + "link set lo up",
        a + "link set " + veth_a_ + " up", b + "link set " + veth_b_ + " up"};
    for (const std::string& step : steps) {
      if (!shell(step)) return "`" + step + "` failed: " + readText(dir_ + "/shell.log");
    }
    return "";
  }

  // A command of the test's own (ip, tc); false when it fails (its output in dir_/shell.log).
  bool shell(const std::string& command) { return runShell(command, dir_ + "/shell.log") == 0; }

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

  std::string masterUri() const { return "http://" + address_a_ + ":11311"; }

  // Host A's master; this process on host B (watch_); simb on host B as the README has it
  // (sim.launch ns:=simb publish_clock:=false, then sim_args). "" once simb is heard on host B,
  // otherwise what failed.
  std::string startMasterAndSimB(const std::string& node_name, const std::vector<std::string>& sim_args) {
    onHost("roscore", ns_a_, address_a_, {"roscore", "-p", "11311"});
    const std::string joined = joinHostB(node_name);
    if (!joined.empty()) return joined;
    watch_ = std::make_unique<HostBWatch>();
    startSimB("sim_b", sim_args);
    if (!spinUntil([&] { return watch_->hearsTheSim(); }, 60.0)) return "simb not heard on host B";
    return "";
  }

  // simb on host B under process name (its log dir_/name.log).
  size_t startSimB(const std::string& name, const std::vector<std::string>& sim_args) {
    std::vector<std::string> argv = {"roslaunch", "--wait", "quadruped_launch", "sim.launch", "ns:=simb",
                                     "frame_prefix:=simb/", "publish_clock:=false"};
    argv.insert(argv.end(), sim_args.begin(), sim_args.end());
    return onHost(name, ns_b_, address_b_, argv);
  }

  // This process joins host B under node_name (anonymous) and waits for A's master: "" when it
  // answers, otherwise what failed.
  std::string joinHostB(const std::string& node_name) {
    root_ns_ = ::open("/proc/self/ns/net", O_RDONLY);
    if (root_ns_ < 0) return "cannot open /proc/self/ns/net";
    const int b = ::open(("/run/netns/" + ns_b_).c_str(), O_RDONLY);
    if (b < 0) return "cannot open /run/netns/" + ns_b_;
    const bool entered = ::setns(b, CLONE_NEWNET) == 0;
    ::close(b);
    if (!entered) return "setns into " + ns_b_ + " failed";
    ::setenv("ROS_MASTER_URI", masterUri().c_str(), 1);
    ::setenv("ROS_IP", address_b_.c_str(), 1);
    ::unsetenv("ROS_HOSTNAME");
    int argc = 0;
    ros::init(argc, nullptr, node_name, ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
    for (int i = 0; i < 300 && !ros::master::check(); ++i) sleepSeconds(0.1);
    return ros::master::check() ? "" : "no master at " + masterUri() + " from host B";
  }

  void TearDown() override {
    // The processes, by their pids, the last started first; then anything they left behind in
    // the namespaces (nodes of a roslaunch that was killed), by the pids the namespaces hold.
    // A lossy link's relay goes last: this node leaves the master over it.
    for (size_t i = processes_.size(); i-- > 0;) {
      if (!(has_relay_ && i == relay_)) processes_[i].stop();
    }
    watch_.reset();
    if (ros::isStarted()) {
      ros::shutdown();
      ros::waitForShutdown();
    }
    if (has_relay_) {
      processes_[relay_].stop();
      std::printf("%s", tail(processes_[relay_].log, 400).c_str());
    }
    if (root_ns_ >= 0) {
      ::setns(root_ns_, CLONE_NEWNET);  // this process back where it came from
      ::close(root_ns_);
      root_ns_ = -1;
    }
    for (const std::pair<bool, std::string>& ns : {std::make_pair(made_a_, ns_a_), std::make_pair(made_b_, ns_b_)}) {
      if (ns.first) killAllIn(ns.second, "left in");
    }
    if (made_b_) runShell("ip netns delete " + ns_b_, dir_ + "/delete.log");
    if (made_a_) runShell("ip netns delete " + ns_a_, dir_ + "/delete.log");  // the veth pair goes with them
    if (!HasFailure()) std::system(("rm -rf " + shellQuote(dir_)).c_str());
    else std::printf("kept %s for inspection\n", dir_.c_str());
  }

  // SIGKILL to every process in namespace ns but this one, by the pids `ip netns pids` lists
  // (what a host's power cut would stop); says each as "<what> ns: pid N, killed".
  void killAllIn(const std::string& ns, const std::string& what) {
    std::istringstream pids(capturePids(ns));
    for (long pid; pids >> pid;) {
      if (pid == ::getpid()) continue;
      std::printf("%s %s: pid %ld, killed\n", what.c_str(), ns.c_str(), pid);
      ::kill(static_cast<pid_t>(pid), SIGKILL);
    }
  }

  std::string capturePids(const std::string& ns) {
    const std::string log = dir_ + "/pids_" + ns + ".log";
    runShell("ip netns pids " + ns, log);
    return readText(log);
  }

  std::string logs() const {
    std::string out;
    for (const Process& p : processes_) out += "--- " + p.name + "\n" + tail(p.log) + "\n";
    return out;
  }

  const std::string address_a_, address_b_, tag_;
  std::string dir_, ns_a_, ns_b_, veth_a_, veth_b_;
  bool made_a_ = false, made_b_ = false;
  int root_ns_ = -1;
  std::vector<Process> processes_;
  bool has_relay_ = false;
  size_t relay_ = 0;  // lossy_link.py's place in processes_ (makeHosts with a lossy link)
  std::unique_ptr<HostBWatch> watch_;
};

}  // namespace quadruped_launch_test
