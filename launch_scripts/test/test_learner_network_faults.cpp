// Faults of the network between the README's two hosts (two_hosts.h: network namespaces joined by
// a veth pair, 10.213.9.1 for A and 10.213.9.2 for B, beside test_learner_two_hosts' 10.213.7.x):
// host A runs the master and train.launch remote_sims:=simb (sim 0 and the learner, which records
// its bag), host B the sim simb and this test's node. Each test makes one fault while simb is in
// the middle of an episode:
//   - the link taken down for 20 s and brought back (`ip link set VETH down`, then up);
//   - 10% packet loss and 50 ms delay each way for 15 s, then removed: what `tc qdisc add dev VETH
//     root netem loss 10% delay 50ms` on both ends would do, made by lossy_link.py between two TUN
//     devices instead of the veth pair (the kernel the suite runs on may have no netem; the relay
//     works wherever TUN does, and its seeded drops are the same each run);
//   - host B's processes killed (SIGKILL to every process `ip netns pids` lists but this test) and
//     the sim started again there;
//   - Ctrl-C on host A while the link is down and simb's reset is running or failing (the learner
//     still saves, writes its done marker and exits without roslaunch escalating).
// Each checks that the learner kept running (the same node, its counts never going back), ended
// the episode the fault cut as interrupted and said so (its done marker's and statistics' counters,
// its log), stored no transition that joins two episodes or crosses the gap (every transition of
// its final checkpoint's replay goes from a step to one 1..n_step steps later of the same episode
// of the same sim process, as its bag has them), lost none (one transition for every step after an
// episode's first that its bag holds, replay = env steps) and stores simb's transitions again once
// the link or the sim is back. It prints the recovery time: from the link restored (or the new
// sim's first step heard) to the learner's first action for a step >= 1 of a new episode of simb
// heard on host B (the learner stored that step's transition just before it sent the action).
// The learner's ~answer_timeout is 3 s here (default 10 s): it gives simb's episode up 6 s after
// its answer went unanswered, well inside the 20 s outage.
// Skipped, saying why, where network namespaces cannot be made (not root, no CAP_SYS_ADMIN, no iproute2).
#include <gtest/gtest.h>

#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/LearnerStatistics.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "learner_test_helpers.h"
#include "two_hosts.h"

using namespace quadruped_launch_test;

namespace {

const int kEpisodeSteps = 50;
const double kAnswerTimeout = 3.0;

// One step the learner handled, as its bag has it.
struct StepKey {
  std::string topic;
  uint64_t session = 0, episode_id = 0;
  uint32_t step_index = 0;
};

std::string observationBytes(const std::vector<float>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}
std::string observationBytes(const Eigen::VectorXf& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), static_cast<size_t>(v.size()) * sizeof(float));
}

// What the learner's bag and final checkpoint say about its transitions.
struct StoredTransitions {
  int64_t replay = 0;              // transitions in the checkpoint's replay
  int64_t steps_after_first = 0;   // steps of the bag after their episode's first
  int64_t simb_steps_after_first = 0;
  int64_t across = 0;              // transitions not from one step to a later one of its episode
  int64_t gaps = 0;                // steps of the bag that do not follow the step before in their episode
  std::string first_problem;
};

StoredTransitions readStored(const std::string& bag_path, const std::string& checkpoint) {
  StoredTransitions out;
  std::unordered_map<std::string, std::vector<StepKey>> by_observation;
  // Per sim topic: the last step handled (session, episode, index) to check the order.
  std::map<std::string, StepKey> last;
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    const quadruped_msgs::EnvStep::ConstPtr step = m.instantiate<quadruped_msgs::EnvStep>();
    if (!step) continue;
    const StepKey key{m.getTopic(), step->session, step->episode_id, step->step_index};
    by_observation[observationBytes(step->observation)].push_back(key);
    if (!step->first) {
      ++out.steps_after_first;
      if (key.topic == "/simb/step") ++out.simb_steps_after_first;
      const auto previous = last.find(key.topic);
      const bool follows = previous != last.end() && previous->second.session == key.session &&
                           previous->second.episode_id == key.episode_id &&
                           previous->second.step_index + 1 == key.step_index;
      if (!follows) {
        ++out.gaps;
        if (out.first_problem.empty()) {
          out.first_problem = key.topic + ": step " + std::to_string(key.step_index) + " of episode " +
                              std::to_string(key.episode_id) + " handled without the step before it";
        }
      }
    } else if (step->step_index != 0) {
      ++out.gaps;
    }
    last[key.topic] = key;
  }
  bag.close();
  const std::unique_ptr<quadruped_mpo::Agent> agent = loadAgent(checkpoint);
  const int n_step = agent->config().mpo.n_step;
  out.replay = agent->replaySize();
  for (int64_t i = 0; i < out.replay; ++i) {
    const quadruped_mpo::Transition t = agent->replay().at(i);
    const auto from = by_observation.find(observationBytes(t.observation));
    const auto to = by_observation.find(observationBytes(t.next_observation));
    bool within = false;
    if (from != by_observation.end() && to != by_observation.end()) {
      for (const StepKey& a : from->second) {
        for (const StepKey& b : to->second) {
          within = within || (a.topic == b.topic && a.session == b.session && a.episode_id == b.episode_id &&
                              b.step_index > a.step_index && b.step_index <= a.step_index + n_step);
        }
      }
    }
    if (!within) {
      ++out.across;
      if (out.first_problem.empty()) out.first_problem = "transition " + std::to_string(i) + " joins no two steps of one episode";
    }
  }
  return out;
}

class NetworkFaults : public TwoHosts {
 protected:
  NetworkFaults() : TwoHosts("10.213.9", "qnetfault") {}

  // The graph: master and simb (heard here), then train.launch on host A until Ctrl-C, the learner
  // recording its bag; returns once simb has run a whole episode with the learner.
  void startGraph() {
    const std::string started = startMasterAndSimB("learner_network_faults_watch", simArguments());
    ASSERT_EQ(started, "") << logs();
    statistics_ = std::make_unique<StatisticsLog>();
    out_ = dir_ + "/run";
    // Its pace puts the link's fall mid-episode (midEpisode()), not after simb's episode has ended.
    std::ofstream(dir_ + "/learner.yaml") << kTwoHostsLearnerSettings << "answer_timeout: " << kAnswerTimeout
                                          << "\ncheckpoint_every_steps: 0\nstatistics_period: 1\n";
    train_ = onHost("train_a", ns_a_, address_a_,
                    {"roslaunch", "--wait", "quadruped_launch", "train.launch", "remote_sims:=simb",
                     "max_environment_steps:=0", "episode_steps:=" + std::to_string(kEpisodeSteps),
                     "publish_rate:=10", "record:=true", "config:=" + dir_ + "/learner.yaml", "output_dir:=" + out_});
    ASSERT_TRUE(spinUntil([&] { return watch_->hearsSim0(); }, 60.0)) << "sim 0 not heard on host B\n" << logs();
    ASSERT_TRUE(spinUntil([&] { return simbEpisodesEnded() >= 1; }, 90.0)) << "simb ran no episode\n" << logs();
    learner_uri_ = nodeUri("/learner");
    ASSERT_FALSE(learner_uri_.empty());
  }

  std::vector<std::string> simArguments() const {
    return {"episode_steps:=" + std::to_string(kEpisodeSteps), "publish_rate:=10"};
  }

  int simbEpisodesEnded() const {
    int ended = 0;
    for (const auto& step : watch_->steps) ended += step->last;
    return ended;
  }

  // Waits until simb is in the middle of an episode the learner drives (a step 10..40 heard);
  // that step.
  quadruped_msgs::EnvStep midEpisode() {
    quadruped_msgs::EnvStep step;
    EXPECT_TRUE(spinUntil(
        [&] {
          if (watch_->steps.empty()) return false;
          step = *watch_->steps.back();
          return step.step_index >= 10 && step.step_index <= 40;
        },
        60.0))
        << logs();
    return step;
  }

  // The arrival time of the learner's first action to simb after `after` for a step >= 1 of an
  // episode other than `cut` (and of the current session when `session` is not 0); waits up to 90 s.
  // Negative when none came.
  double firstTransitionAfter(double after, uint64_t cut, uint64_t session = 0) {
    double at = -1;
    spinUntil(
        [&] {
          std::set<std::pair<uint64_t, uint32_t>> steps_of_session;
          for (size_t i = 0; i < watch_->steps.size(); ++i) {
            const auto& s = watch_->steps[i];
            if (watch_->step_times[i] >= after && (session == 0 || s->session == session)) {
              steps_of_session.insert({s->episode_id, s->step_index});
            }
          }
          for (size_t i = 0; i < watch_->actions.size(); ++i) {
            const auto& a = watch_->actions[i];
            if (watch_->action_times[i] >= after && a->step_index >= 1 && a->episode_id != cut &&
                steps_of_session.count({a->episode_id, a->step_index})) {
              at = watch_->action_times[i];
              return true;
            }
          }
          return false;
        },
        90.0);
    return at;
  }

  // Lets simb finish an episode that began after `after`, then stops train.launch with Ctrl-C
  // and reads the learner's done marker.
  std::map<std::string, std::string> finishRun(double after) {
    const bool ended = spinUntil(
        [&] {
          for (size_t i = 0; i < watch_->steps.size(); ++i) {
            if (watch_->step_times[i] >= after && watch_->steps[i]->last) return true;
          }
          return false;
        },
        90.0);
    EXPECT_TRUE(ended) << "simb finished no episode after the fault\n" << logs();
    spinFor(1.5);  // the learner's next periodic statistics, with the counts of the fault
    EXPECT_EQ(nodeUri("/learner"), learner_uri_) << "the learner is not the process it was before the fault";
    processes_[train_].stop();
    EXPECT_TRUE(fileExists(out_ + "/done")) << logs();
    return readKeyValues(out_ + "/done");
  }

  // What every fault leaves: the learner's counts never went back, the interrupted episode and
  // the fault counted (in the done marker and its last statistics), no transition across the
  // gap or joining two episodes, none lost.
  void expectTheLearnerKeptItsState(const std::map<std::string, std::string>& done) {
    ASSERT_TRUE(done.count("environment_steps")) << logs();
    EXPECT_EQ(done.at("replay_size"), done.at("environment_steps"));
    EXPECT_EQ(done.at("foreign_steps"), "0");
    const auto& all = statistics_->all();
    ASSERT_FALSE(all.empty());
    for (size_t i = 1; i < all.size(); ++i) {
      EXPECT_GE(all[i].environment_steps, all[i - 1].environment_steps) << "statistics message " << i;
      EXPECT_GE(all[i].episodes, all[i - 1].episodes) << "statistics message " << i;
      EXPECT_GE(all[i].replay_size, all[i - 1].replay_size) << "statistics message " << i;
    }
    const StoredTransitions stored = readStored(out_ + "/training.bag", out_ + "/checkpoint.bin");
    std::printf("learner: %s env steps, replay %ld, bag: %ld steps after a first (simb %ld); %s interrupted episodes, "
                "sim_timeouts %s, sim_failed_resets %s, sim_outages %s (longest %s s), sim_restarts %s, "
                "sim_broken_episodes %s, sim_resent_answers %s\n",
                done.at("environment_steps").c_str(), static_cast<long>(stored.replay),
                static_cast<long>(stored.steps_after_first), static_cast<long>(stored.simb_steps_after_first),
                done.at("interrupted_episodes").c_str(), done.at("sim_timeouts").c_str(),
                done.at("sim_failed_resets").c_str(), done.at("sim_outages").c_str(),
                done.at("sim_longest_outage_s").c_str(), done.at("sim_restarts").c_str(),
                done.at("sim_broken_episodes").c_str(), done.at("sim_resent_answers").c_str());
    EXPECT_EQ(stored.across, 0) << stored.first_problem;
    EXPECT_EQ(stored.gaps, 0) << stored.first_problem;
    EXPECT_EQ(stored.replay, stored.steps_after_first) << "a transition lost or one too many";
    EXPECT_EQ(std::to_string(stored.replay), done.at("replay_size"));
  }

  // Rows of the learner's learning curve so far (one per episode it ended).
  size_t curveRows() const { return readCsv(out_ + "/learning_curve.csv").rows.size(); }

  // The learner said in its log what happened.
  bool learnerSaid(const std::string& text) const { return readText(processes_[train_].log).find(text) != std::string::npos; }

  // Prints the learner's log lines about simb (what it said of the fault).
  void printWhatTheLearnerSaid() const {
    std::istringstream lines(readText(processes_[train_].log));
    for (std::string line; std::getline(lines, line);) {
      if (line.find("/simb/") != std::string::npos && line.find("learner") != std::string::npos) {
        std::printf("  learner said: %s\n", line.c_str());
      }
    }
  }

  const quadruped_msgs::LearnerStatistics& lastStatistics() const { return statistics_->all().back(); }

  std::unique_ptr<StatisticsLog> statistics_;
  std::string out_, learner_uri_;
  size_t train_ = 0;
};

TEST_F(NetworkFaults, ALinkDownFor20SecondsEndsTheEpisodeAndTheLearnerResumesWhenItIsBack) {
  const std::string why = makeHosts();
  if (!why.empty()) GTEST_SKIP() << "network namespaces cannot be made here: " << why;
  startGraph();
  if (HasFatalFailure()) return;
  const quadruped_msgs::EnvStep cut = midEpisode();
  ASSERT_TRUE(shell("ip -n " + ns_b_ + " link set " + veth_b_ + " down")) << readText(dir_ + "/shell.log");
  const double down = wallNow();
  // Nothing crosses now: this node on B hears nothing of A either. The learner gives simb's
  // episode up 2 x kAnswerTimeout after its last answer and then tries to reset simb, whose host
  // it cannot reach, while it goes on with sim 0 on its own host: the episodes it ends are rows of
  // its curve. The window counted starts 3 s after that give-up.
  const double window = 2 * kAnswerTimeout + 3.0;
  sleepSeconds(window);
  const size_t rows_before = curveRows();
  sleepSeconds(20.0 - window);
  const size_t rows_during = curveRows() - rows_before;
  ASSERT_TRUE(shell("ip -n " + ns_b_ + " link set " + veth_b_ + " up")) << readText(dir_ + "/shell.log");
  const double up = wallNow();
  const double first = firstTransitionAfter(up, cut.episode_id);
  ASSERT_GT(first, 0) << "the learner stored no transition of simb after the link came back\n" << logs();
  std::printf("link down %.1f s (simb cut at step %u of episode %lu); recovery: %.2f s from the link restored to the "
              "learner's first transition of simb's new episode\n",
              up - down, cut.step_index, static_cast<unsigned long>(cut.episode_id), first - up);
  const std::map<std::string, std::string> done = finishRun(first);
  printWhatTheLearnerSaid();
  expectTheLearnerKeptItsState(done);
  std::printf("sim 0: %zu episodes ended in the last %.0f s of the outage, after simb was given up (the learner's curve)\n",
              rows_during, 20.0 - window);
  // A reset of the unreachable simb must not hold the learner: the call lasts until TCP gives up.
  EXPECT_GE(rows_during, 2u) << "the learner hardly went on with sim 0 while it tried to reset simb";
  // The cut episode was given up and ended as interrupted; the outage was said and counted.
  EXPECT_GE(std::stoi(done.at("sim_timeouts")), 1);
  EXPECT_GE(std::stoi(done.at("sim_outages")), 1);
  EXPECT_GE(std::stoi(done.at("interrupted_episodes")), 1);
  EXPECT_GE(lastStatistics().sim_timeouts, 1u);
  EXPECT_GE(lastStatistics().interrupted_episodes, 1u);
  EXPECT_TRUE(learnerSaid("ends there as interrupted")) << tail(processes_[train_].log);
  EXPECT_TRUE(learnerSaid("answers again after")) << tail(processes_[train_].log);
}

TEST_F(NetworkFaults, CtrlCWhileTheRemoteSimIsOutOfReachStillSavesAndExits) {
  const std::string why = makeHosts();
  if (!why.empty()) GTEST_SKIP() << "network namespaces cannot be made here: " << why;
  startGraph();
  if (HasFatalFailure()) return;
  midEpisode();
  ASSERT_TRUE(shell("ip -n " + ns_b_ + " link set " + veth_b_ + " down")) << readText(dir_ + "/shell.log");
  // simb given up (the learner says its episode ended as interrupted: two answer timeouts, later
  // on a loaded machine), its reset running or failing: then Ctrl-C on host A.
  const double deadline = wallNow() + 2 * kAnswerTimeout + 30.0;
  while (!learnerSaid("ends there as interrupted") && wallNow() < deadline) sleepSeconds(0.2);
  sleepSeconds(2.0);
  processes_[train_].stop();
  ASSERT_TRUE(shell("ip -n " + ns_b_ + " link set " + veth_b_ + " up")) << readText(dir_ + "/shell.log");
  const std::map<std::string, std::string> done = readKeyValues(out_ + "/done");
  ASSERT_TRUE(done.count("reason")) << logs();
  EXPECT_EQ(done.at("reason"), "shutdown requested");
  EXPECT_EQ(done.at("checkpoint_saved"), "true");
  EXPECT_EQ(done.at("replay_size"), done.at("environment_steps"));
  EXPECT_GE(std::stoi(done.at("sim_timeouts")), 1);
  // The learner ended on its own (a reset of the unreachable sim still running did not hold it):
  // roslaunch had no need to escalate to SIGTERM.
  EXPECT_FALSE(learnerSaid("escalating to SIGTERM")) << tail(processes_[train_].log);
  const StoredTransitions stored = readStored(out_ + "/training.bag", out_ + "/checkpoint.bin");
  EXPECT_EQ(stored.across, 0) << stored.first_problem;
  EXPECT_EQ(stored.replay, stored.steps_after_first);
}

TEST_F(NetworkFaults, TenPercentLossAndFiftyMillisecondsDelayLoseNoTransition) {
  // The hosts joined by lossy_link.py: this kernel's tc may have no netem.
  const std::string why = makeHosts(LOSSY_LINK_SCRIPT);
  if (!why.empty()) GTEST_SKIP() << "network namespaces cannot be made here: " << why;
  startGraph();
  if (HasFatalFailure()) return;
  const quadruped_msgs::EnvStep cut = midEpisode();
  ASSERT_EQ(::kill(processes_[relay_].pid, SIGUSR1), 0);  // 10% loss, 50 ms delay each way from now
  const double start = wallNow();
  const size_t actions_before = watch_->actions.size();
  spinFor(15.0);
  const size_t actions_during = watch_->actions.size() - actions_before;
  ASSERT_EQ(::kill(processes_[relay_].pid, SIGUSR2), 0);
  const double clear = wallNow();
  // Lossy, not cut: simb went on with the learner through it.
  std::printf("10%% loss, 50 ms delay for %.1f s from step %u of episode %lu: %zu actions to simb heard on host B "
              "meanwhile\n",
              clear - start, cut.step_index, static_cast<unsigned long>(cut.episode_id), actions_during);
  EXPECT_GT(actions_during, 10u) << "simb hardly stepped under loss and delay\n" << logs();
  const double first = firstTransitionAfter(clear, static_cast<uint64_t>(-1));
  ASSERT_GT(first, 0) << logs();
  std::printf("recovery: %.2f s from the loss and delay removed to the learner's next transition of simb\n", first - clear);
  const std::map<std::string, std::string> done = finishRun(clear);
  printWhatTheLearnerSaid();
  expectTheLearnerKeptItsState(done);
  // TCP resends what the link drops: no step is lost between the sim and the learner.
  EXPECT_EQ(done.at("sim_broken_episodes"), "0");
}

TEST_F(NetworkFaults, TheRemoteSimsHostStoppedAndStartedAgainEndsTheEpisodeAndTheLearnerResumes) {
  const std::string why = makeHosts();
  if (!why.empty()) GTEST_SKIP() << "network namespaces cannot be made here: " << why;
  startGraph();
  if (HasFatalFailure()) return;
  const quadruped_msgs::EnvStep cut = midEpisode();
  // Host B stops: every process in its namespace but this test's.
  killAllIn(ns_b_, "host B stopped:");
  for (Process& p : processes_) p.running();  // reaps the killed ones this test started
  const double stopped = wallNow();
  sleepSeconds(5.0);
  startSimB("sim_b_again", simArguments());
  // The sim is back when its first step (a new session) is heard here.
  double back = -1;
  uint64_t session = 0;
  ASSERT_TRUE(spinUntil(
      [&] {
        for (size_t i = 0; i < watch_->steps.size(); ++i) {
          if (watch_->step_times[i] > stopped && watch_->steps[i]->session != cut.session) {
            back = watch_->step_times[i];
            session = watch_->steps[i]->session;
            return true;
          }
        }
        return false;
      },
      60.0))
      << "the new sim on host B was not heard\n" << logs();
  const double first = firstTransitionAfter(back, static_cast<uint64_t>(-1), session);
  ASSERT_GT(first, 0) << "the learner stored no transition of the new sim\n" << logs();
  std::printf("host B stopped at step %u of episode %lu, its sim back %.1f s later; recovery: %.2f s from the new "
              "sim's first step to the learner's first transition of it\n",
              cut.step_index, static_cast<unsigned long>(cut.episode_id), back - stopped, first - back);
  const std::map<std::string, std::string> done = finishRun(first);
  printWhatTheLearnerSaid();
  expectTheLearnerKeptItsState(done);
  EXPECT_GE(std::stoi(done.at("interrupted_episodes")), 1);
  EXPECT_GE(std::stoi(done.at("sim_restarts")), 1);
  // One answer sent again: the one the stop cut (before the give-up). The new sim's first answer
  // reached it though the reset came before its subscription to the actions (it gets the awaited
  // answer on connecting): otherwise it waits answer_timeout for the resend.
  EXPECT_EQ(done.at("sim_resent_answers"), "1");
  EXPECT_GE(lastStatistics().sim_restarts, 1u);
  EXPECT_TRUE(learnerSaid("restarted")) << tail(processes_[train_].log);
}

}  // namespace
