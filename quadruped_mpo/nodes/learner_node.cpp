// The MPO learner on the ROS graph: the ROS-free Agent (quadruped_mpo/agent.h) behind the bundled
// `step` topics of one or more sim nodes. For each step it acts with the current policy and
// publishes the Action (same episode_id and step_index) to that sim; the agent stores the n-step
// transitions and runs the gradient steps: in lockstep a fixed number per environment step before
// the action goes out (same seed, same curve as the in-process runner train_move), or free-running
// on a learner thread beside paced sims. Every episode starts with a reset of its sim; sim 0's
// with the seed the agent gives (Agent::nextEpisodeSeed, as in-process), so with one sim both paths
// see the same episodes. A step the sim reached with another action than the learner's answer to
// the step before (EnvStep.applied_*: a command by hand, a step service call, a paced sim's held
// answer) stores no transition and is counted (foreign_steps: statistics, progress line, done).
// Several sims run their episodes at once, each as one of the agent's actors (its own n-step
// adder into the one replay); sim 0 runs the agent's seed sequence and the evaluation episodes.
//
// Topics (relative to the node's namespace): <sim>/step (in), <sim>/action (out), <sim>/reset
// (service) per entry of ~sim_namespaces; mirror_map (in, latched, from the symmetry node);
// statistics (out, quadruped_msgs/LearnerStatistics: one at the start, one per episode, and
// every ~statistics_period). The run around the agent is train_move's (training_run.h): in
// ~checkpoint_dir checkpoint.bin, learning_curve.csv (~csv_path overrides), settings.yaml (the
// agent's settings and the node's: gait_symmetry and evaluate read the run) and done.
// A sim that stops answering (its host unreachable, its process gone) is given up after twice
// ~answer_timeout: its episode ends as interrupted, and its reset is tried again until it answers;
// the statistics and the done marker count such faults (sim_watch.h), the log says when each
// begins and ends.
#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/LearnerStatistics.h>
#include <ros/ros.h>

#include <Eigen/Core>

#include <atomic>
#include <csignal>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "applied_action.h"
#include "bag_recorder.h"
#include "env_step_info.h"
#include "graph_waits.h"
#include "learner_params.h"
#include "mirror_from_message.h"
#include "quadruped_common/node_main.h"
#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/agent/agent_fields.h"
#include "quadruped_mpo/agent/checkpoint_config.h"
#include "quadruped_mpo/agent/learner_thread.h"
#include "quadruped_mpo/core/product_precision.h"
#include "quadruped_mpo/agent/training_run.h"
#include "statistics_message.h"
#include "sim_channel.h"
#include "step_stream.h"

namespace quadruped_mpo_node {

namespace {

constexpr const char* kNode = "learner";
// s (wall) a reset of a reachable sim is waited for before the shutdown tick collects its answer
// (a reset over a healthy link takes milliseconds), and between two resets of an unreachable one.
constexpr double kResetWait = 1.0;
constexpr double kResetRetry = 0.5;

// Set by SIGINT/SIGTERM; the node polls it, saves and shuts down (ROS's own handler would not save).
std::atomic<bool> g_shutdown_requested{false};
std::atomic<int> g_signals{0};  // a second signal stops at once

void onSignal(int) {
  g_shutdown_requested = true;
  ++g_signals;
}

}  // namespace

class LearnerNode {
 public:
  LearnerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh) {
    readParameters(pnh);
    Eigen::setNbThreads(config_.threads);
    try {
      quadruped_mpo::setProductPrecision(quadruped_mpo::parseProductPrecision(config_.matmul_precision));
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument("parameter ~matmul_precision = " + config_.matmul_precision + ": " + std::string(e.what()));
    }
    statistics_pub_ = nh_.advertise<quadruped_msgs::LearnerStatistics>("statistics", 100);
    // One channel per sim: its step topic (subscribed first: a paced sim steps on while it
    // connects, and the connection must be up by the first reset), action topic, reset service.
    for (std::size_t k = 0; k < config_.sim_namespaces.size(); ++k) {
      sims_.push_back(std::make_unique<SimChannel>(nh_, config_.sim_namespaces[k], [this, k](const quadruped_msgs::EnvStep& msg) {
        if (!finished_) handleStep(static_cast<int>(k), msg);
      }));
    }
    if (!createAgent()) return;  // the run is done already
    // The sims' reset services, step topics and subscriptions to our actions.
    waitForSims(sims_, static_cast<std::uint32_t>(config_.action_subscribers), g_shutdown_requested);
    // ... and for recorders (rosbag, tests) that must see every statistics row.
    waitFor(ros::getGlobalCallbackQueue(), g_shutdown_requested,
            [&] { return statistics_pub_.getNumSubscribers() >= static_cast<std::uint32_t>(config_.wait_for_subscribers); },
            5.0, std::to_string(config_.wait_for_subscribers) + " subscribers to " + statistics_pub_.getTopic());
    if (g_shutdown_requested || !ros::ok()) {
      ros::shutdown();  // stopped while waiting: nothing ran, nothing to save
      return;
    }
    shutdown_timer_ = nh_.createWallTimer(ros::WallDuration(0.1), &LearnerNode::onShutdownTick, this);
    if (config_.statistics_period > 0) {
      statistics_timer_ = nh_.createWallTimer(ros::WallDuration(config_.statistics_period), &LearnerNode::onStatisticsTick, this);
    }
    run_->startClock();
    started_ = true;
    ROS_INFO("%s: %s, %s, batch %d, seed %lu, %zu sim(s), %s -> %s%s", kNode, condition(),
             config_.learning ? quadruped_mpo::toString(agent_->config().schedule) : "not learning",
             agent_->config().mpo.batch_size, static_cast<unsigned long>(agent_->config().mpo.seed), sims_.size(),
             scheduleText(config_.learning, agent_->config()).c_str(), config_.checkpoint_dir.c_str(),
             run_->resumed() ? (" (resumed at episode " + std::to_string(agent_->episodes()) + ")").c_str() : "");
    // Where this run starts (a resumed one: the checkpoint's counters), before any step.
    publishStatistics(agent_->currentStatistics());
    if (run_->budgetReached()) {
      finish("the budget was reached before this start");
      return;
    }
    // The learner thread of the free-running schedule.
    if (config_.learning && agent_->config().schedule == quadruped_mpo::LearnerSchedule::kFreeRunning) {
      learner_thread_ = std::make_unique<quadruped_mpo::LearnerThread>(agent_.get());
    }
    // Every sim runs its own episodes at once, each one of the agent's actors.
    for (std::size_t k = 0; k < sims_.size(); ++k) startEpisode(static_cast<int>(k));
  }

  ~LearnerNode() {
    if (learner_thread_) learner_thread_->stop();
  }

  // After spin: ROS stopped without us (rosnode kill, the master gone): the same end, without a
  // graph (a checkpoint if between episodes, the done marker).
  void stop() {
    if (started_) finish("ROS shut down");
  }

 private:
  void readParameters(ros::NodeHandle& pnh) {
    ParamReader reader(pnh, kNode);
    config_ = readNodeConfig(&reader);
    agent_config_ = readAgentConfig(&reader, config_);
    if (agent_config_.mpo.condition != quadruped_mpo::Condition::kNormal && !config_.use_mirror) {
      throw std::invalid_argument(std::string("parameter ~use_mirror = false, but ~condition = ") + condition() +
                                  " needs the mirror map");
    }
    // Acting and storing only: the free-running schedule without its learner thread never steps.
    if (!config_.learning) agent_config_.schedule = quadruped_mpo::LearnerSchedule::kFreeRunning;
    reader.warnUnknown();
    reader.logSummary();
  }

  // The agent, with the mirror map when one is used, and the run around it (resumed from a
  // checkpoint when asked). False when the run is done already (~resume auto): nothing to do.
  bool createAgent() {
    std::optional<quadruped_mpo::MpoMirror> mirror;
    if (config_.use_mirror) {
      mirror = waitForMirrorMap(nh_, config_.mirror_map_topic, agent_config_.mpo.observation_dim,
                                agent_config_.mpo.action_dim, g_shutdown_requested);
    }
    if (g_shutdown_requested || !ros::ok()) throw std::runtime_error("shut down while waiting for the mirror map");
    std::string sim_names;
    for (std::size_t k = 0; k < sims_.size(); ++k) sim_names += (k ? "," : "") + sims_[k]->ns();
    // A resumed run goes on with the settings its checkpoint was made with.
    const std::string resume_from =
        quadruped_mpo::TrainingRun::resumeSource(nodeRunConfig(config_, sim_names));
    if (!resume_from.empty()) {
      std::vector<std::string> taken;
      agent_config_ = quadruped_mpo::checkpointConfig(resume_from, agent_config_, &taken);
      for (const std::string& field : taken) ROS_INFO("%s: the checkpoint's %s", kNode, field.c_str());
    }
    agent_ = std::make_unique<quadruped_mpo::Agent>(agent_config_, mirror);
    run_ = std::make_unique<quadruped_mpo::TrainingRun>(
        nodeRunConfig(config_, sim_names), agent_.get(),
        [](const std::string& line) { ROS_INFO("%s: %s", kNode, line.c_str()); });
    run_->setRowHook([this](const quadruped_mpo::StatisticsRow& row) { onRow(row); });
    if (!run_->open()) {
      ros::shutdown();
      return false;
    }
    ROS_INFO("%s: learning curve -> %s, checkpoints -> %s", kNode, run_->curvePath().c_str(),
             run_->checkpointPath().c_str());
    if (!config_.record_bag.empty()) {
      std::string robot_description;
      nh_.getParam("robot_description", robot_description);
      recorder_ = std::make_unique<BagRecorder>(config_.record_bag, run_->settingsText(), robot_description);
      recorder_->recordTopics(nh_, config_.record_topics);
    }
    return true;
  }

  const char* condition() const { return quadruped_mpo::toString(agent_config_.mpo.condition); }

  // Starts sim k's next episode with a reset whose first step goes to the agent (actor k) at once.
  // Sim 0 resets with the seed the agent gives (the in-process runner resets with the same, and
  // sim 0 runs the evaluation episodes); the others with their own sim's seed sequence. The reset
  // runs in a thread of its own (SimChannel): the learner waits kResetWait s for it at most, and
  // not at all while the sim is out of reach, so that an unreachable sim does not hold the others
  // back; the shutdown tick collects a later answer. A failed reset (the sim gone, its host out of
  // reach) is tried again by the tick, every kResetRetry s while the outage lasts.
  void startEpisode(int k) {
    SimChannel& sim = *sims_[k];
    if (sim.resetPending() || !sim.watch().resetDue(ros::WallTime::now().toSec(), kResetRetry)) return;
    const double wait = sim.watch().inOutage() ? 0.0 : kResetWait;
    quadruped_msgs::EnvStep first;
    if (sim.requestReset(k == 0, k == 0 ? agent_->nextEpisodeSeed() : 0, wait, &first) == SimChannel::ResetResult::kDone) {
      handleStep(k, first);
    }
  }

  // Every step of a sim whose episodes the learner runs, from its topic or a reset's answer, once.
  // Before the learner's first reset of it (and while its reset fails) a sim is not listened to.
  void handleStep(int k, const quadruped_msgs::EnvStep& msg) {
    SimChannel& sim = *sims_[k];
    if (!sim.active()) return;
    const StepVerdict verdict = sim.stream().accept(msg.session, msg.episode_id, msg.step_index, msg.first, msg.last);
    if (verdict == StepVerdict::kStale) return;
    sim.stepped();
    if (recorder_ && verdict != StepVerdict::kRestarted && verdict != StepVerdict::kBroken) recorder_->step(sim.name(), msg);
    if (verdict == StepVerdict::kRestarted) {
      // A new sim process: the episode it was running is gone (the reset below starts a new one,
      // whose first step flushes the agent's episode as a truncation).
      ROS_WARN("%s: %s restarted (a new session); the agent's episode ends there and a new one starts (%lu restarts "
               "so far)",
               kNode, sim.name().c_str(), static_cast<unsigned long>(sim.stream().restarts()));
      startEpisode(k);
      return;
    }
    if (verdict == StepVerdict::kBroken) {
      // The next first step interrupts the agent's episode: the adder flushes it as a truncation,
      // so no transition joins the two.
      ROS_WARN("%s: %s: step %u of episode %lu does not follow the last step handled (a lost message?); "
               "that episode ends there (%lu so far)",
               kNode, sim.name().c_str(), msg.step_index, static_cast<unsigned long>(msg.episode_id),
               static_cast<unsigned long>(sim.stream().brokenEpisodes()));
      startEpisode(k);
      return;
    }
    feed(k, msg);
  }

  // Hands one step of sim k to the agent (its actor k) and publishes the answer. A step the sim
  // reached with another action than our answer to the step before stores no transition.
  void feed(int k, const quadruped_msgs::EnvStep& msg) {
    SimChannel& sim = *sims_[k];
    quadruped_mpo::StepInfo info = stepInfo(msg);
    if (!msg.first) {
      const quadruped_msgs::Action& answer = sim.lastAnswer();
      const std::string foreign =
          foreignAnswer(msg.applied_by, msg.applied_step_index, msg.applied_action, answer.step_index, answer.action);
      if (!foreign.empty()) {
        info.foreign_action = true;
        if (!said_foreign_) {
          said_foreign_ = true;
          ROS_WARN("%s: %s: step %u of episode %lu was reached by %s, not by the learner's answer; such steps store no "
                   "transition and are counted as foreign_steps (statistics, progress line, done) (said once)",
                   kNode, sim.name().c_str(), msg.step_index, static_cast<unsigned long>(msg.episode_id),
                   foreign.c_str());
        }
        ROS_DEBUG("%s: %s: step %u of episode %lu reached by %s", kNode, sim.name().c_str(), msg.step_index,
                  static_cast<unsigned long>(msg.episode_id), foreign.c_str());
      }
    }
    const Eigen::VectorXf* action = nullptr;
    try {
      action = &agent_->observe(k, msg.observation.data(), static_cast<int>(msg.observation.size()), info);
    } catch (const std::exception& e) {
      // A step the agent refuses (wrong size, NaN, bad flags) changes nothing; the episode is dropped.
      ROS_ERROR("%s: %s: refused step %u of episode %lu: %s; starting a new episode", kNode, sim.name().c_str(),
                msg.step_index, static_cast<unsigned long>(msg.episode_id), e.what());
      startEpisode(k);
      return;
    }
    if (!msg.last) {
      sim.answer(msg, *action);
      if (recorder_) recorder_->action(sim.actions().getTopic(), sim.lastAnswer());
      return;
    }
    episodeEnded(k);
  }

  // After a last step of sim k: rows out, then stop, checkpoint, and its next episode.
  void episodeEnded(int k) {
    run_->writeRows();
    if (run_->finished()) {
      finish("the budget was reached");
      return;
    }
    if (g_shutdown_requested) {
      finish("shutdown requested");
      return;
    }
    bool restart_others = false;
    if (run_->checkpointDue()) {
      // The agent saves between episodes only: the other sims' episodes end here (their steps so
      // far kept as truncated transitions) and start again after the save.
      restart_others = !agent_->betweenEpisodes();
      agent_->interruptEpisode();
      run_->checkpoint("periodic");
    }
    startEpisode(k);
    for (std::size_t j = 0; restart_others && j < sims_.size(); ++j) {
      if (static_cast<int>(j) != k && sims_[j]->active()) startEpisode(static_cast<int>(j));
    }
  }

  // Each row the run writes: a warning for skipped updates, the statistics message.
  void onRow(const quadruped_mpo::StatisticsRow& row) {
    if (row.skipped_updates > logged_skipped_updates_) {
      // A non-finite loss or gradient: the learner kept its parameters and skipped that update.
      ROS_WARN("%s: %ld update(s) skipped for a non-finite loss or gradient (%ld in all); parameters kept", kNode,
               static_cast<long>(row.skipped_updates - logged_skipped_updates_), static_cast<long>(row.skipped_updates));
      logged_skipped_updates_ = row.skipped_updates;
    }
    publishStatistics(row);
  }

  void publishStatistics(const quadruped_mpo::StatisticsRow& row) {
    quadruped_msgs::LearnerStatistics msg = statisticsMessage(row, condition(), run_->lastEpisodeReturn(),
                                                              run_->lastEvaluationReturn(), agent_->interruptedEpisodes(),
                                                              simFaults());
    msg.header.stamp = ros::Time::now();
    statistics_pub_.publish(msg);
  }

  // The sims' timeouts, failed resets, outages, restarts and broken episodes, summed.
  SimFaults simFaults() const {
    SimFaults faults;
    for (const auto& sim : sims_) faults.add(sim->watch(), sim->stream());
    return faults;
  }

  void onStatisticsTick(const ros::WallTimerEvent&) {
    if (!finished_) publishStatistics(agent_->currentStatistics());
  }

  // Ctrl-C / SIGTERM, a failed reset, a lockstep handshake that hangs.
  void onShutdownTick(const ros::WallTimerEvent&) {
    if (finished_) return;
    if (g_shutdown_requested) {
      // The agent checkpoints between episodes: let a running episode end if its sim still
      // answers (only the learner was stopped), for ~shutdown_grace seconds at most.
      if (agent_->betweenEpisodes() || g_signals > 1 || config_.shutdown_grace <= 0) {
        finish("shutdown requested");
      } else if (grace_start_.isZero()) {
        grace_start_ = ros::WallTime::now();
        ROS_INFO("%s: shutdown requested; finishing the running episode to save (%.0f s at most)", kNode,
                 config_.shutdown_grace);
      } else if ((ros::WallTime::now() - grace_start_).toSec() > config_.shutdown_grace) {
        finish("shutdown requested");
      }
      if (finished_) return;
    }
    for (std::size_t k = 0; k < sims_.size(); ++k) checkSim(static_cast<int>(k));
  }

  // A reset's late answer: its first step. A sim whose reset failed: try again. A lost answer (or
  // step): sent again once, then the episode is given up and a new one started.
  void checkSim(int k) {
    SimChannel& sim = *sims_[k];
    if (sim.resetPending()) {
      quadruped_msgs::EnvStep first;
      if (sim.pollReset(&first) == SimChannel::ResetResult::kDone) handleStep(k, first);
      return;
    }
    if (!sim.active() || !sim.checkAnswer(config_.answer_timeout)) startEpisode(k);
  }


  // The end: learner thread stopped, then the run's end (a running episode interrupted,
  // checkpoint, done marker), ros::shutdown.
  void finish(const std::string& reason) {
    if (finished_) return;
    finished_ = true;
    if (learner_thread_) learner_thread_->stop();
    run_->finish(reason, simFaults().doneLines());
    if (recorder_) recorder_->close();
    ros::shutdown();
  }

  ros::NodeHandle nh_;
  LearnerNodeConfig config_;
  quadruped_mpo::AgentConfig agent_config_;
  std::unique_ptr<quadruped_mpo::Agent> agent_;
  std::unique_ptr<quadruped_mpo::TrainingRun> run_;
  std::unique_ptr<BagRecorder> recorder_;  // ~record_bag
  std::vector<std::unique_ptr<SimChannel>> sims_;
  std::int64_t logged_skipped_updates_ = 0;
  bool said_foreign_ = false;  // the first foreign step was logged
  bool started_ = false;   // the constructor got through its waits
  bool finished_ = false;
  ros::WallTime grace_start_;  // when a signal began waiting for the running episode

  std::unique_ptr<quadruped_mpo::LearnerThread> learner_thread_;  // the free-running schedule's

  ros::Publisher statistics_pub_;
  ros::WallTimer shutdown_timer_;
  ros::WallTimer statistics_timer_;
};

}  // namespace quadruped_mpo_node

int main(int argc, char** argv) {
  // Our own SIGINT handler: Ctrl-C asks the node to save before it shuts down; a stop asked for
  // while the constructor waits (for the sims, the mirror map) ends it quietly; after spin, the
  // node saves what ROS stopped without it.
  quadruped_common::NodeMainHooks<quadruped_mpo_node::LearnerNode> hooks;
  hooks.init_options = ros::init_options::NoSigintHandler;
  hooks.after_init = [] {
    std::signal(SIGINT, quadruped_mpo_node::onSignal);
    std::signal(SIGTERM, quadruped_mpo_node::onSignal);
  };
  hooks.stop_requested = [] { return quadruped_mpo_node::g_shutdown_requested.load(); };
  hooks.after_spin = [](quadruped_mpo_node::LearnerNode& node) { node.stop(); };
  return quadruped_common::runNode(argc, argv, "learner", quadruped_mpo_node::learnerUsage, hooks);
}
