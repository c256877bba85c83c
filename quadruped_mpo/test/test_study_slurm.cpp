// run_study.py --backend slurm on a real Slurm: the test starts a one-node cluster of its own
// (Debian's munged, slurmctld and slurmd, as root, on private ports, with a temporary state
// directory, munge key and munged socket), submits the small preset's runs of one task and batch
// (both conditions, 2 seeds) as one job array and checks that every learning curve equals the
// local backend's row for row; a task cancelled with scancel mid-run and submitted again resumes
// from its checkpoint and ends with the local run's curve; a finished array submitted again is
// skipped run by run. Every daemon the test started is stopped by its pid.
// Without the Slurm packages (slurmctld slurmd slurm-client munge) or where the daemons cannot
// start (not root), the cluster tests are skipped saying why.
// Paths of the programs come from the build (compile definitions).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "study_test_helpers.h"

namespace {

using namespace quadruped_mpo_study_test;

const std::string kTrainMove = QUADRUPED_MPO_TRAIN_MOVE;
const std::string kRunStudy = QUADRUPED_MPO_SCRIPTS "/run_study.py";
const std::string kPlotStudy = QUADRUPED_MPO_SCRIPTS "/plot_study.py";
const std::string kPython = QUADRUPED_MPO_PYTHON;

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');) out.push_back(field);
  return out;
}

// A learning curve's rows without its gradient_steps_per_second column (wall-clock).
std::vector<std::string> curveWithoutRate(const std::string& path) {
  const std::vector<std::string> rows = lines(readFile(path));
  if (rows.empty()) return rows;
  const std::vector<std::string> header = fields(rows[0]);
  const auto rate = std::find(header.begin(), header.end(), "gradient_steps_per_second") - header.begin();
  std::vector<std::string> out;
  for (const std::string& row : rows) {
    std::string kept;
    const std::vector<std::string> f = fields(row);
    for (long i = 0; i < static_cast<long>(f.size()); ++i) {
      if (i != rate) kept += (kept.empty() ? "" : ",") + f[i];
    }
    out.push_back(kept);
  }
  return out;
}

// The program's path: on PATH or in the sbin/bin directories Debian puts the daemons in.
std::string findProgram(const std::string& name) {
  std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  path += ":/usr/sbin:/usr/bin:/sbin:/bin";
  std::istringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

// A TCP port nobody listens on now (the kernel's pick).
int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t size = sizeof(address);
  int port = -1;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size) == 0) {
    port = ntohs(address.sin_port);
  }
  if (fd >= 0) ::close(fd);
  return port;
}

// Output of a command (stdout only).
std::string capture(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;) out.append(buffer, n);
  ::pclose(pipe);
  return out;
}

void sleepSeconds(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

// A daemon in the foreground, started by this test: its pid, output into log.
struct Daemon {
  std::string name;
  std::string log;
  pid_t pid = -1;
  bool running() {
    if (pid <= 0) return false;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      pid = -1;
      return false;
    }
    return true;
  }
  // SIGTERM, then SIGKILL when it is still there after 20 s.
  void stop() {
    if (pid <= 0) return;
    ::kill(pid, SIGTERM);
    for (int i = 0; i < 200; ++i) {
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        return;
      }
      sleepSeconds(0.1);
    }
    std::printf("%s (pid %d) ignored SIGTERM: SIGKILL\n", name.c_str(), static_cast<int>(pid));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    pid = -1;
  }
};

Daemon spawn(const std::string& name, const std::vector<std::string>& argv, const std::string& log) {
  Daemon daemon{name, log, -1};
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    std::perror(argv[0].c_str());
    ::_exit(127);
  }
  daemon.pid = pid;
  return daemon;
}

std::string tail(const std::string& path, size_t characters = 3000) {
  const std::string text = readFile(path);
  return text.size() > characters ? "..." + text.substr(text.size() - characters) : text;
}

// One node, one partition: munged with its own key and socket, slurmctld and slurmd in the
// foreground (so their pids are the ones this test forked), SLURM_CONF pointing at the config.
class OneNodeSlurm {
 public:
  // "" when it runs; otherwise why not (the tests skip saying so).
  std::string start(const std::string& dir) {
    dir_ = dir;
    for (const char* program : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel", "sinfo"}) {
      const std::string path = findProgram(program);
      if (path.empty()) {
        return std::string("the Slurm daemons are not installed (") + program +
               " not found; Debian packages slurmctld slurmd slurm-client munge, "
               "launch_scripts/scripts/debian_packages.txt)";
      }
      paths_.push_back(path);
    }
    if (::geteuid() != 0) return "the one-node Slurm cluster runs its daemons as root, and this test is not root";
    ::mkdir(dir.c_str(), 0755);
    for (const char* sub : {"munge", "state", "spool", "log"}) ::mkdir((dir + "/" + sub).c_str(), 0700);
    const std::string key = dir + "/munge/munge.key";
    // munge's own key: 1024 random bytes, readable by its owner only (munged checks).
    std::ifstream random("/dev/urandom", std::ios::binary);
    std::string bytes(1024, '\0');
    random.read(&bytes[0], static_cast<std::streamsize>(bytes.size()));
    writeFile(key, bytes);
    ::chmod(key.c_str(), 0400);
    const std::string socket = dir + "/munge/munge.socket";
    daemons_.push_back(spawn("munged", {path("munged"), "--foreground", "--force", "--key-file=" + key,
                                        "--socket=" + socket, "--pid-file=" + dir + "/munge/munged.pid",
                                        "--log-file=" + dir + "/log/munged.log", "--seed-file=" + dir + "/munge/seed"},
                             dir + "/log/munged.out"));
    for (int i = 0; i < 100 && !exists(socket); ++i) sleepSeconds(0.1);
    if (!exists(socket)) return "munged did not start: " + tail(dir + "/log/munged.out") + tail(dir + "/log/munged.log");

    char host[256] = {0};
    ::gethostname(host, sizeof(host) - 1);
    const int ctld_port = freePort(), slurmd_port = freePort();
    const long cpus = std::max(1L, std::min(2L, ::sysconf(_SC_NPROCESSORS_ONLN)));
    std::ostringstream conf;
    conf << "ClusterName=quadruped_test\n"
         << "SlurmctldHost=" << host << "(127.0.0.1)\n"
         << "SlurmctldPort=" << ctld_port << "\nSlurmdPort=" << slurmd_port << "\n"
         << "SlurmUser=root\nSlurmdUser=root\n"
         << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << socket << "\n"
         << "StateSaveLocation=" << dir << "/state\nSlurmdSpoolDir=" << dir << "/spool\n"
         << "SlurmctldPidFile=" << dir << "/slurmctld.pid\nSlurmdPidFile=" << dir << "/slurmd.pid\n"
         << "SlurmctldLogFile=" << dir << "/log/slurmctld.log\nSlurmdLogFile=" << dir << "/log/slurmd.log\n"
         << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
         << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
         << "MpiDefault=none\nSwitchType=switch/none\nSelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
         << "ReturnToService=2\nMailProg=/bin/true\n"
         << "NodeName=quadruped_test_node NodeHostname=" << host << " NodeAddr=127.0.0.1 CPUs=" << cpus
         << " State=UNKNOWN\n"
         << "PartitionName=quadruped_test Nodes=quadruped_test_node Default=YES MaxTime=INFINITE State=UP\n";
    const std::string conf_path = dir + "/slurm.conf";
    writeFile(conf_path, conf.str());
    ::setenv("SLURM_CONF", conf_path.c_str(), 1);  // sbatch, squeue, scancel and the jobs read it
    daemons_.push_back(spawn("slurmctld", {path("slurmctld"), "-D", "-f", conf_path}, dir + "/log/slurmctld.out"));
    daemons_.push_back(
        spawn("slurmd", {path("slurmd"), "-D", "-N", "quadruped_test_node", "-f", conf_path}, dir + "/log/slurmd.out"));

    // The node idle: the cluster takes jobs. A daemon that exits has not started.
    for (int i = 0; i < 600; ++i) {
      for (Daemon& daemon : daemons_) {
        if (!daemon.running()) {
          return daemon.name + " did not start: " + tail(daemon.log) + tail(dir + "/log/" + daemon.name + ".log");
        }
      }
      const std::string state = capture(shellQuote(path("sinfo")) + " --noheader --format=%T 2>/dev/null");
      if (state.find("idle") != std::string::npos) return "";
      sleepSeconds(0.1);
    }
    return "";  // running but not idle after 60 s: the test's own check fails on it
  }

  bool idle() { return capture(shellQuote(path("sinfo")) + " --noheader --format=%T 2>/dev/null").find("idle") != std::string::npos; }

  // No job left in the queue (after 120 s: false).
  bool waitQueueEmpty() {
    for (int i = 0; i < 1200; ++i) {
      const std::string queue = capture(shellQuote(path("squeue")) + " --noheader --array --format=%i 2>/dev/null");
      if (queue.find_first_not_of(" \n") == std::string::npos) return true;
      sleepSeconds(0.1);
    }
    return false;
  }

  void stop() {
    if (!daemons_.empty() && daemons_.size() == 3 && daemons_[1].running()) {
      // Whatever is still queued goes first, so that no job step outlives its slurmd.
      std::system((shellQuote(path("scancel")) + " --full --user=root > /dev/null 2>&1").c_str());
      waitQueueEmpty();
    }
    // slurmd, slurmctld, munged: in the reverse order of their starts, each by its pid.
    for (auto daemon = daemons_.rbegin(); daemon != daemons_.rend(); ++daemon) daemon->stop();
    daemons_.clear();
    ::unsetenv("SLURM_CONF");
  }

  std::string path(const std::string& program) const {
    static const char* names[] = {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel", "sinfo"};
    for (size_t i = 0; i < paths_.size(); ++i) {
      if (program == names[i]) return paths_[i];
    }
    return program;
  }
  std::string logs() const {
    std::string out;
    for (const char* file : {"slurmctld.log", "slurmd.log"}) out += std::string("--- ") + file + "\n" + tail(dir_ + "/log/" + file);
    return out;
  }

 private:
  std::string dir_;
  std::vector<std::string> paths_;
  std::vector<Daemon> daemons_;
};

class StudySlurm : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/quadruped_slurm_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    ::chmod(dir_.c_str(), 0755);  // munged wants the socket's directories searchable
  }
  void TearDown() override {
    slurm_.stop();
    if (!HasFailure()) std::system(("rm -rf " + shellQuote(dir_)).c_str());
    else std::printf("kept %s for inspection\n", dir_.c_str());
  }
  // The small preset's grid for one task and batch: both conditions, 2 seeds (4 runs).
  std::string study(const std::string& output, const std::string& options) const {
    return kPython + " " + shellQuote(kRunStudy) + " --preset small --tasks walk --batches 256 --output-dir " +
           shellQuote(output) + " --train-move " + shellQuote(kTrainMove) + " --plot-study " + shellQuote(kPlotStudy) +
           " " + options;
  }
  std::string slurmOptions() const { return "--backend slurm --sbatch-program " + shellQuote(slurm_.path("sbatch")); }
  std::string dir_;
  OneNodeSlurm slurm_;
};

const char* kRuns[] = {"walk_normal_b256_s0", "walk_normal_b256_s1", "walk_augmented_b256_s0", "walk_augmented_b256_s1"};

TEST_F(StudySlurm, AJobArrayGivesTheLocalCurvesAndACancelledTaskResumesToTheSameCurve) {
  const std::string why = slurm_.start(dir_ + "/cluster");
  if (!why.empty()) GTEST_SKIP() << "no Slurm cluster: " << why;
  ASSERT_TRUE(slurm_.idle()) << "the one-node cluster's node is not idle\n" << slurm_.logs();

  // The local backend and the Slurm one: the same curves, row for row (gradient steps/s aside).
  const std::string local = dir_ + "/local", cluster = dir_ + "/slurm";
  ASSERT_EQ(run(study(local, "--jobs 2 --no-plot --seeds 0,1"), dir_ + "/local.log"), 0) << readFile(dir_ + "/local.log");
  ASSERT_EQ(run(study(cluster, slurmOptions() + " --seeds 0,1 --wait --cpus-per-task 1 --time 10:00 "
                                                "--sbatch=--job-name=quadruped_study_test"),
                dir_ + "/slurm.log"),
            0)
      << readFile(dir_ + "/slurm.log") << slurm_.logs();
  const std::string submitted = readFile(dir_ + "/slurm.log");
  EXPECT_NE(submitted.find("4 of 4 runs finished"), std::string::npos) << submitted;
  const std::string script = readFile(cluster + "/slurm/study.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-3\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --job-name=quadruped_study_test\n"), std::string::npos) << script;
  for (const char* name : kRuns) {
    const std::vector<std::string> expected = curveWithoutRate(local + "/" + name + "/learning_curve.csv");
    const std::vector<std::string> got = curveWithoutRate(cluster + "/" + name + "/learning_curve.csv");
    ASSERT_EQ(expected.size(), 17u) << name;  // header, 12 training and 4 evaluation episodes
    ASSERT_EQ(got.size(), expected.size()) << name;
    for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], expected[i]) << name << " row " << i;
    EXPECT_TRUE(exists(cluster + "/" + name + "/done")) << name;
    EXPECT_NE(readFile(cluster + "/" + name + "/train.log").find("# slurm job "), std::string::npos) << name;
  }
  // Collected and drawn as a local study is (run_study.py ran plot_study.py after the array).
  for (const char* file : {"returns.png", "summary.md"}) EXPECT_TRUE(exists(cluster + "/" + file)) << file;

  // The finished array again: every run skipped by train_move --resume, nothing redone.
  const std::string before = readFile(cluster + "/walk_normal_b256_s0/learning_curve.csv");
  ASSERT_EQ(run(study(cluster, slurmOptions() + " --seeds 0,1 --wait --no-plot"), dir_ + "/again.log"), 0)
      << readFile(dir_ + "/again.log");
  const std::string again = readFile(dir_ + "/again.log");
  size_t skipped = 0;
  for (size_t at = again.find("skipped (done)"); at != std::string::npos; at = again.find("skipped (done)", at + 1)) ++skipped;
  EXPECT_EQ(skipped, 4u) << again;
  EXPECT_EQ(readFile(cluster + "/walk_normal_b256_s0/learning_curve.csv"), before);

  // A longer run (6000 env steps, a checkpoint every 200: 4 episodes), cancelled with scancel once
  // its first checkpoint is there, then submitted again: it resumes and ends with the curve of
  // the same run done locally in one go.
  const std::string longer = "--seeds 0 --conditions normal --env-steps 6000 --no-plot";
  const std::string victim = dir_ + "/cancel/walk_normal_b256_s0";
  ASSERT_EQ(run(study(dir_ + "/cancel", slurmOptions() + " " + longer), dir_ + "/cancel_submit.log"), 0)
      << readFile(dir_ + "/cancel_submit.log");
  const std::string submit = readFile(dir_ + "/cancel_submit.log");
  const size_t at = submit.find("submitted job array ");
  ASSERT_NE(at, std::string::npos) << submit;
  const std::string job = std::to_string(std::atol(submit.c_str() + at + std::strlen("submitted job array ")));
  for (int i = 0; i < 1200 && !exists(victim + "/checkpoint.bin"); ++i) sleepSeconds(0.1);
  ASSERT_TRUE(exists(victim + "/checkpoint.bin")) << "no checkpoint in 120 s\n" << readFile(victim + "/train.log") << slurm_.logs();
  ASSERT_EQ(run(shellQuote(slurm_.path("scancel")) + " " + job, dir_ + "/scancel.log"), 0) << readFile(dir_ + "/scancel.log");
  ASSERT_TRUE(slurm_.waitQueueEmpty()) << "job " << job << " still queued after scancel\n" << slurm_.logs();
  ASSERT_FALSE(exists(victim + "/done")) << "the run ended before scancel: nothing was cancelled mid-run";
  const size_t rows_at_cancel = lines(readFile(victim + "/learning_curve.csv")).size();
  EXPECT_NE(readFile(dir_ + "/cancel/slurm/" + job + "_0.out").find("CANCELLED"), std::string::npos)
      << readFile(dir_ + "/cancel/slurm/" + job + "_0.out");

  ASSERT_EQ(run(study(dir_ + "/cancel", slurmOptions() + " " + longer + " --wait"), dir_ + "/resume.log"), 0)
      << readFile(dir_ + "/resume.log") << slurm_.logs();
  // The second task's output (from its command line on): it resumed, and did not start over.
  const std::string log = readFile(victim + "/train.log");
  const std::string second = log.substr(log.rfind("\n$ ") == std::string::npos ? 0 : log.rfind("\n$ "));
  EXPECT_NE(second.find("resumed"), std::string::npos) << log;
  EXPECT_EQ(second.find("\nepisode 1 "), std::string::npos) << "the resubmitted task started afresh\n" << log;
  ASSERT_EQ(run(study(dir_ + "/cancel_local", "--jobs 1 " + longer), dir_ + "/cancel_local.log"), 0)
      << readFile(dir_ + "/cancel_local.log");
  const std::vector<std::string> expected = curveWithoutRate(dir_ + "/cancel_local/walk_normal_b256_s0/learning_curve.csv");
  const std::vector<std::string> got = curveWithoutRate(victim + "/learning_curve.csv");
  EXPECT_LT(rows_at_cancel, expected.size()) << "the cancelled run's curve was not partial";
  ASSERT_EQ(expected.size(), 161u);  // header, 120 training and 40 evaluation episodes
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], expected[i]) << "row " << i;
}

// Without a cluster: the batch script of a dry run, and bad input refused naming it.
TEST_F(StudySlurm, ADryRunPrintsTheBatchScriptAndBadInputIsRefusedNamingIt) {
  const std::string out = dir_ + "/dry";
  ASSERT_EQ(run(study(out, "--seeds 0,1 --backend slurm --dry-run --partition cpu --time 2:00:00 --mem 2G "
                           "--account lab --cpus-per-task 1 --jobs 3 --sbatch=--qos=low '--sbatch=--comment=a b'"),
                dir_ + "/dry.log"),
            0)
      << readFile(dir_ + "/dry.log");
  const std::string script = readFile(dir_ + "/dry.log");
  for (const char* line : {"#!/bin/bash\n", "#SBATCH --array=0-3%3\n", "#SBATCH --partition=cpu\n", "#SBATCH --time=2:00:00\n",
                           "#SBATCH --mem=2G\n", "#SBATCH --account=lab\n", "#SBATCH --cpus-per-task=1\n",
                           "#SBATCH --qos=low\n", "#SBATCH --comment=\"a b\"\n", "#SBATCH --requeue\n"}) {
    EXPECT_NE(script.find(line), std::string::npos) << line << " missing in\n" << script;
  }
  for (const char* name : kRuns) EXPECT_NE(script.find(std::string("/") + name + " --resume"), std::string::npos) << name;
  EXPECT_FALSE(exists(out)) << "a dry run wrote " << out;

  // The script, run as an array task would be (no Slurm needed): its run, in its train.log.
  ASSERT_EQ(run("SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_JOB_ID=7 bash " + shellQuote(dir_ + "/dry.log"), dir_ + "/task.log"), 0)
      << readFile(dir_ + "/task.log");
  EXPECT_TRUE(exists(out + "/walk_augmented_b256_s0/done"));
  EXPECT_NE(readFile(out + "/walk_augmented_b256_s0/train.log").find("# slurm job 7_2 on "), std::string::npos);
  EXPECT_EQ(run("SLURM_ARRAY_TASK_ID=9 bash " + shellQuote(dir_ + "/dry.log"), dir_ + "/task.log"), 2);
  EXPECT_NE(readFile(dir_ + "/task.log").find("no run 9 in this array (0-3)"), std::string::npos) << readFile(dir_ + "/task.log");

  const std::string log = dir_ + "/bad.log";
  EXPECT_EQ(run(study(out, "--backend pbs"), log), 2);
  EXPECT_NE(readFile(log).find("unknown backend 'pbs' in --backend"), std::string::npos) << readFile(log);
  EXPECT_EQ(run(study(out, "--backend slurm --sbatch-program /nonexistent/sbatch"), log), 2);
  EXPECT_NE(readFile(log).find("needs sbatch"), std::string::npos) << readFile(log);
  EXPECT_NE(readFile(log).find("/nonexistent/sbatch"), std::string::npos) << readFile(log);
  EXPECT_EQ(run(study(out, "--partition cpu"), log), 2);  // local backend
  EXPECT_NE(readFile(log).find("--partition is only for --backend slurm"), std::string::npos) << readFile(log);
  EXPECT_EQ(run(study(out, "--backend slurm --dry-run --sbatch qos=low"), log), 2);
  EXPECT_NE(readFile(log).find("'qos=low' is not an sbatch option"), std::string::npos) << readFile(log);
}

}  // namespace
