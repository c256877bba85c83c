// The MPO learner on the ROS graph: the ROS-free Agent (quadruped_mpo/agent.h) behind the bundled
// `step` topics of one or more sim nodes. For each step it acts with the current policy and
// publishes the Action (same episode_id and step_index) to that sim; the agent stores the n-step
// transitions and runs the gradient steps: in lockstep a fixed number per environment step before
// the action goes out (same seed, same curve as the in-process runner train_move), or free-running
// on a learner thread beside paced sims. Every episode starts with a reset of its sim; sim 0's
// with the seed the agent gives (Agent::nextEpisodeSeed, as in-process), so with one sim both paths
// see the same episodes.
// Several sims run their episodes at once, each as one of the agent's actors (its own n-step
// adder into the one replay); sim 0 runs the agent's seed sequence and the evaluation episodes.
//
// Topics (relative to the node's namespace): <sim>/step (in), <sim>/action (out), <sim>/reset
// (service) per entry of ~sim_namespaces; mirror_map (in, latched, from the symmetry node);
// statistics (out, quadruped_msgs/LearnerStatistics: one at the start, one per episode, and
// every ~statistics_period). Files in ~checkpoint_dir: checkpoint.bin,
// learning_curve.csv (the in-process runner's format; ~csv_path overrides), config.txt, done.
#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/LearnerStatistics.h>
#include <quadruped_msgs/MirrorMap.h>
#include <quadruped_msgs/Reset.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <Eigen/Core>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "env_step_info.h"
#include "learner_params.h"
#include "mirror_from_message.h"
#include "quadruped_common/atomic_file.h"
#include "quadruped_common/csv_writer.h"
#include "quadruped_mpo/agent.h"
#include "quadruped_mpo/experiment.h"
#include "quadruped_sim/seed_sequence.h"
#include "step_stream.h"

namespace quadruped_mpo_node {

namespace {

constexpr const char* kNode = "learner";

// Set by SIGINT/SIGTERM; the node polls it, saves and shuts down (ROS's own handler would not save).
std::atomic<bool> g_shutdown_requested{false};
std::atomic<int> g_signals{0};  // a second signal stops at once

void onSignal(int) {
  g_shutdown_requested = true;
  ++g_signals;
}

// "123.4" or "-" for NaN (the in-process runner's progress format).
std::string number(double value, int precision = 1) {
  if (std::isnan(value)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << value;
  return out.str();
}

// Spins queue until done() holds, ROS stops or a shutdown is requested; every period seconds
// (wall) says what it waits for. Returns done().
template <typename Done>
bool waitFor(ros::CallbackQueue* queue, Done done, double period, const std::string& what) {
  ros::WallTime next_message = ros::WallTime::now() + ros::WallDuration(period);
  while (!done() && ros::ok() && !g_shutdown_requested) {
    queue->callAvailable(ros::WallDuration(0.05));
    if (ros::WallTime::now() >= next_message && !done()) {
      ROS_INFO("%s: waiting for %s", kNode, what.c_str());
      next_message = ros::WallTime::now() + ros::WallDuration(period);
    }
  }
  return done();
}

}  // namespace

// The node's own parameters (the agent's are read by readAgentConfig).
struct LearnerNodeConfig {
  std::vector<std::string> sim_namespaces{""};  // "" is the node's own namespace
  std::string mirror_map_topic = "mirror_map";
  // Wait for the mirror map in the normal condition too (it only feeds policy_mirror_error there,
  // as in the in-process runner); the augmented condition always needs it.
  bool use_mirror = true;
  std::string checkpoint_dir = "learner";      // relative paths: the node's working directory (ROS_HOME)
  std::string csv_path;                        // "": <checkpoint_dir>/learning_curve.csv
  std::string resume;                          // "": a fresh run; "auto": checkpoint_dir's if present; or a file
  int checkpoint_every_steps = 10000;          // env steps between checkpoints (at the next episode end); 0: end only
  int max_environment_steps = 0;               // stop after the episode that reaches it (0: no limit)
  int max_gradient_steps = 0;                  // the same for gradient steps (0: no limit)
  bool learning = true;                        // false: act and store only (benchmarks)
  double statistics_period = 1.0;              // s (wall) between periodic statistics; 0: one per episode only
  int threads = 1;                             // Eigen/OpenMP threads of the learner's products
  int wait_for_subscribers = 0;                // hold the first episode until this many listen to statistics
  int action_subscribers = 1;                  // ... and until this many listen to each sim's actions (+1: a recorder)
  double shutdown_grace = 5.0;                 // s (wall) a signal waits for the running episode to end
  double answer_timeout = 10.0;                // s (wall) without a step after an answer before resending; 0: never

  void validate() const {
    const auto bad = [](const std::string& name, const std::string& value, const std::string& why) {
      throw std::invalid_argument("parameter ~" + name + " = " + value + " " + why);
    };
    if (sim_namespaces.empty()) bad("sim_namespaces", "[]", "is empty: name at least one sim ('' is this namespace)");
    if (sim_namespaces.size() > static_cast<std::size_t>(quadruped_mpo::Agent::kMaxActors)) {
      bad("sim_namespaces", std::to_string(sim_namespaces.size()) + " sims",
          "is more than the agent's " + std::to_string(quadruped_mpo::Agent::kMaxActors) + " actors");
    }
    for (std::size_t i = 0; i < sim_namespaces.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (sim_namespaces[i] == sim_namespaces[j]) bad("sim_namespaces", "'" + sim_namespaces[i] + "'", "is listed twice");
      }
    }
    if (mirror_map_topic.empty()) bad("mirror_map_topic", "''", "is empty");
    if (checkpoint_dir.empty()) bad("checkpoint_dir", "''", "is empty");
    if (checkpoint_every_steps < 0) bad("checkpoint_every_steps", std::to_string(checkpoint_every_steps), "is negative");
    if (max_environment_steps < 0) bad("max_environment_steps", std::to_string(max_environment_steps), "is negative");
    if (max_gradient_steps < 0) bad("max_gradient_steps", std::to_string(max_gradient_steps), "is negative");
    if (!(std::isfinite(statistics_period) && statistics_period >= 0)) {
      bad("statistics_period", std::to_string(statistics_period), "is not a period >= 0");
    }
    if (threads < 1) bad("threads", std::to_string(threads), "is below 1");
    if (!(std::isfinite(shutdown_grace) && shutdown_grace >= 0)) {
      bad("shutdown_grace", std::to_string(shutdown_grace), "is not a time >= 0");
    }
    if (wait_for_subscribers < 0) bad("wait_for_subscribers", std::to_string(wait_for_subscribers), "is negative");
    if (action_subscribers < 1) bad("action_subscribers", std::to_string(action_subscribers), "is below 1 (the sim itself)");
    if (!(std::isfinite(answer_timeout) && answer_timeout >= 0)) {
      bad("answer_timeout", std::to_string(answer_timeout), "is not a time >= 0");
    }
  }
};

class LearnerNode {
 public:
  LearnerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh) {
    readParameters(pnh);
    Eigen::setNbThreads(config_.threads);
    statistics_pub_ = nh_.advertise<quadruped_msgs::LearnerStatistics>("statistics", 100);
    // One channel per sim: its step topic, action topic and reset service.
    for (std::size_t k = 0; k < config_.sim_namespaces.size(); ++k) {
      const std::string& ns = config_.sim_namespaces[k];
      auto sim = std::make_unique<Sim>();
      sim->nh = ns.empty() ? nh_ : ros::NodeHandle(nh_, ns);
      sim->name = sim->nh.resolveName("step");
      sim->action_pub = sim->nh.advertise<quadruped_msgs::Action>("action", 10);
      sim->reset = sim->nh.serviceClient<quadruped_msgs::Reset>("reset");
      sims_.push_back(std::move(sim));
    }
    // Step subscriptions first: a paced sim steps on while they connect (its steps are ignored
    // until the first reset, but the connection must be up by then, or the episode starts with a gap).
    for (std::size_t k = 0; k < sims_.size(); ++k) {
      sims_[k]->step_sub = sims_[k]->nh.subscribe<quadruped_msgs::EnvStep>(
          "step", 1000, [this, k](const quadruped_msgs::EnvStep::ConstPtr& msg) { onStep(static_cast<int>(k), *msg); },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    }
    createAgent();
    openFiles();
    // The sims' reset services: every episode starts with one.
    for (auto& sim : sims_) {
      waitFor(ros::getGlobalCallbackQueue(), [&] { return sim->reset.waitForExistence(ros::Duration(0.2)); }, 5.0,
              "the sim's reset service " + sim->reset.getService() + " (start sim_node there)");
    }
    // ... their step topics (a latched step arrives once connected) ...
    for (auto& sim : sims_) {
      waitFor(ros::getGlobalCallbackQueue(), [&] { return sim->heard; }, 5.0, "a step on " + sim->name);
    }
    // ... and their subscriptions to our actions: a lockstep sim would wait forever for a lost first
    // answer, and a bag recorded for offline training (train_from_bag) needs every action.
    const auto action_listeners = static_cast<std::uint32_t>(config_.action_subscribers);
    for (auto& sim : sims_) {
      waitFor(ros::getGlobalCallbackQueue(), [&] { return sim->action_pub.getNumSubscribers() >= action_listeners; }, 5.0,
              std::to_string(action_listeners) + " subscriber(s) to " + sim->action_pub.getTopic());
    }
    // ... and for recorders (rosbag, tests) that must see every statistics row.
    waitFor(ros::getGlobalCallbackQueue(),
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
    start_time_ = std::chrono::steady_clock::now();
    started_ = true;
    start_gradient_steps_ = agent_->gradientSteps();
    start_steps_ = agent_->environmentSteps() + agent_->evaluationSteps();
    ROS_INFO("%s: %s, %s, batch %d, seed %lu, %zu sim(s), %s -> %s%s", kNode, condition(),
             config_.learning ? quadruped_mpo::toString(agent_->config().schedule) : "not learning",
             agent_->config().mpo.batch_size, static_cast<unsigned long>(agent_->config().mpo.seed), sims_.size(),
             learningRate().c_str(), config_.checkpoint_dir.c_str(),
             resumed_ ? (" (resumed at episode " + std::to_string(agent_->episodes()) + ")").c_str() : "");
    // Where this run starts (a resumed one: the checkpoint's counters), before any step.
    publishStatistics(agent_->currentStatistics());
    if (budgetReached()) {
      finish("the budget was reached before this start");
      return;
    }
    // The learner thread of the free-running schedule.
    if (config_.learning && agent_->config().schedule == quadruped_mpo::LearnerSchedule::kFreeRunning) {
      learner_thread_ = std::thread([this] { learnerLoop(); });
    }
    // Every sim runs its own episodes at once, each one of the agent's actors.
    for (std::size_t k = 0; k < sims_.size(); ++k) startEpisode(static_cast<int>(k));
  }

  ~LearnerNode() { stopLearnerThread(); }

  // After spin: ROS stopped without us (rosnode kill, the master gone): the same end, without a
  // graph (a checkpoint if between episodes, the done marker).
  void stop() {
    if (started_) finish("ROS shut down");
  }

 private:
  // One sim: its topics, what of its step stream was handled, and its first step while it waits for its turn.
  struct Sim {
    ros::NodeHandle nh;
    std::string name;  // its step topic, for messages
    ros::Publisher action_pub;
    ros::Subscriber step_sub;
    ros::ServiceClient reset;
    bool heard = false;   // a step arrived: the subscription is connected
    bool active = false;  // its last reset worked: its steps go to the agent
    StepStream stream;
    // The last answer sent and whether the sim has not stepped since (a lockstep handshake that
    // could hang on a lost message): resent after ~answer_timeout, the sim reset after twice that.
    quadruped_msgs::Action answer;
    bool awaiting = false;
    bool resent = false;
    ros::WallTime answered_at;
  };

  void readParameters(ros::NodeHandle& pnh) {
    ParamReader reader(pnh, kNode);
    agent_config_ = readAgentConfig(&reader);
    reader.read("sim_namespaces", &config_.sim_namespaces);
    reader.read("mirror_map_topic", &config_.mirror_map_topic);
    reader.read("use_mirror", &config_.use_mirror);
    reader.read("checkpoint_dir", &config_.checkpoint_dir);
    reader.read("csv_path", &config_.csv_path);
    reader.read("resume", &config_.resume);
    reader.read("checkpoint_every_steps", &config_.checkpoint_every_steps);
    reader.read("max_environment_steps", &config_.max_environment_steps);
    reader.read("max_gradient_steps", &config_.max_gradient_steps);
    reader.read("learning", &config_.learning);
    reader.read("statistics_period", &config_.statistics_period);
    reader.read("threads", &config_.threads);
    reader.read("wait_for_subscribers", &config_.wait_for_subscribers);
    reader.read("action_subscribers", &config_.action_subscribers);
    reader.read("answer_timeout", &config_.answer_timeout);
    reader.read("shutdown_grace", &config_.shutdown_grace);
    config_.validate();
    if (agent_config_.mpo.augmentation && !config_.use_mirror) {
      throw std::invalid_argument("parameter ~use_mirror = false, but ~condition = augmented needs the mirror map");
    }
    // Acting and storing only: the free-running schedule without its learner thread never steps.
    if (!config_.learning) agent_config_.schedule = quadruped_mpo::LearnerSchedule::kFreeRunning;
    for (const std::string& name : reader.unknown()) {
      ROS_WARN("%s: parameter %s is set but is not a parameter of this node (a typo?); ignored", kNode,
               pnh.resolveName(name).c_str());
    }
  }

  // The agent, with the mirror map when one is used, resumed from a checkpoint when asked.
  void createAgent() {
    std::optional<quadruped_mpo::MpoMirror> mirror;
    if (config_.use_mirror) mirror = waitForMirror();
    if (g_shutdown_requested || !ros::ok()) throw std::runtime_error("shut down while waiting for the mirror map");
    agent_ = std::make_unique<quadruped_mpo::Agent>(agent_config_, mirror);

    std::filesystem::create_directories(config_.checkpoint_dir);
    checkpoint_path_ = config_.checkpoint_dir + "/" + quadruped_mpo::ExperimentFiles::kCheckpoint;
    if (config_.csv_path.empty()) config_.csv_path = config_.checkpoint_dir + "/" + quadruped_mpo::ExperimentFiles::kCurve;
    std::string resume_path;
    if (config_.resume == "auto") {
      if (std::filesystem::exists(checkpoint_path_)) {
        resume_path = checkpoint_path_;
      } else {
        ROS_INFO("%s: ~resume = auto and no %s: starting afresh", kNode, checkpoint_path_.c_str());
      }
    } else if (!config_.resume.empty()) {
      resume_path = config_.resume;
    }
    if (!resume_path.empty()) {
      agent_->load(resume_path);  // names the file and the problem, and leaves the agent as it was
      resumed_ = true;
      ROS_INFO("%s: resumed from %s: %ld episodes, %ld env steps, %ld gradient steps, replay %ld", kNode,
               resume_path.c_str(), static_cast<long>(agent_->episodes()), static_cast<long>(agent_->environmentSteps()),
               static_cast<long>(agent_->gradientSteps()), static_cast<long>(agent_->replaySize()));
    } else {
      // A fresh run replaces the directory's files (as the in-process runner does).
      std::remove(checkpoint_path_.c_str());
    }
    next_checkpoint_ = nextCheckpointAfter(agent_->environmentSteps());
  }

  // Waits (saying so every 5 s) for a mirror map that fits the learner; refuses any other with an error.
  quadruped_mpo::MpoMirror waitForMirror() {
    ros::CallbackQueue queue;
    ros::NodeHandle nh(nh_);
    nh.setCallbackQueue(&queue);
    std::optional<quadruped_mpo::MpoMirror> mirror;
    const std::string topic = nh.resolveName(config_.mirror_map_topic);
    const boost::function<void(const ros::MessageEvent<quadruped_msgs::MirrorMap const>&)> on_map =
        [&](const ros::MessageEvent<quadruped_msgs::MirrorMap const>& event) {
          try {
            mirror = mirrorFromMessage(*event.getMessage(), agent_config_.mpo.observation_dim,
                                       agent_config_.mpo.action_dim, topic + " (published by " + event.getPublisherName() + ")");
          } catch (const std::invalid_argument& e) {
            ROS_ERROR("%s: refused the %s; still waiting for a mirror map that fits", kNode, e.what());
          }
        };
    ros::Subscriber sub = nh.subscribe<quadruped_msgs::MirrorMap, const ros::MessageEvent<quadruped_msgs::MirrorMap const>&>(
        config_.mirror_map_topic, 10, on_map);
    waitFor(&queue, [&] { return mirror.has_value(); }, 5.0,
            "the mirror map on " + topic + " (start the symmetry node: roslaunch quadruped_launch symmetry.launch sim:=false)");
    if (!mirror) return {};
    ROS_INFO("%s: mirror map from %s: %d observation and %d action entries", kNode, topic.c_str(),
             mirror->observation.size(), mirror->action.size());
    return *mirror;
  }

  // The learning curve (appending after the checkpoint's episode when resuming) and config.txt.
  void openFiles() {
    if (resumed_) quadruped_mpo::truncateCurve(config_.csv_path, agent_->episodes());
    const auto parent = std::filesystem::path(config_.csv_path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    curve_ = std::make_unique<quadruped_common::CsvWriter>(config_.csv_path, quadruped_mpo::statisticsColumns(),
                                                           /*append=*/resumed_);
    std::ostringstream description;
    description << "condition=" << condition() << "\nsim_namespaces=";
    for (std::size_t k = 0; k < sims_.size(); ++k) description << (k ? "," : "") << sims_[k]->nh.getNamespace();
    description << "\nlearning=" << (config_.learning ? "true" : "false")
                << "\nmax_environment_steps=" << config_.max_environment_steps
                << "\nmax_gradient_steps=" << config_.max_gradient_steps << '\n'
                << quadruped_mpo::describe(agent_->config());
    quadruped_common::writeFileAtomically(config_.checkpoint_dir + "/" + quadruped_mpo::ExperimentFiles::kConfig,
                                          description.str());
    ROS_INFO("%s: learning curve -> %s, checkpoints -> %s", kNode, config_.csv_path.c_str(), checkpoint_path_.c_str());
  }

  const char* condition() const { return agent_config_.mpo.augmentation ? "augmented" : "normal"; }

  std::string learningRate() const {
    if (!config_.learning) return "no gradient steps";
    if (agent_->config().schedule == quadruped_mpo::LearnerSchedule::kFreeRunning) return "gradient steps on a learner thread";
    std::ostringstream out;
    out << agent_->config().learnerStepsPerEnvironmentStep() << " gradient steps per env step";
    return out.str();
  }

  std::int64_t nextCheckpointAfter(std::int64_t steps) const {
    if (config_.checkpoint_every_steps <= 0) return std::numeric_limits<std::int64_t>::max();
    return (steps / config_.checkpoint_every_steps + 1) * config_.checkpoint_every_steps;
  }

  // The in-process runner's rule: stop at an episode end once a budget is met, unless the
  // evaluation episode due then is still to run.
  bool budgetReached() const {
    return (config_.max_environment_steps > 0 && agent_->environmentSteps() >= config_.max_environment_steps) ||
           (config_.max_gradient_steps > 0 && agent_->gradientSteps() >= config_.max_gradient_steps);
  }

  // Starts sim k's next episode with a reset whose first step goes to the agent (actor k) at once.
  // Sim 0 resets with the seed the agent gives (the in-process runner resets with the same, and
  // sim 0 runs the evaluation episodes); the others with their own sim's seed sequence. A failed
  // reset (the sim is gone) is tried again by the shutdown tick.
  void startEpisode(int k) {
    Sim& sim = *sims_[k];
    quadruped_msgs::Reset srv;
    srv.request.use_seed = k == 0;
    if (k == 0) srv.request.seed = agent_->nextEpisodeSeed();
    sim.awaiting = false;
    if (!sim.reset.call(srv)) {
      ROS_ERROR_THROTTLE(5.0, "%s: the reset service %s failed (is the sim running?); trying again", kNode,
                         sim.reset.getService().c_str());
      sim.active = false;
      return;
    }
    sim.active = true;
    // What the sim published before this reset (its own first episode, a leftover) is stale now.
    sim.stream.skipBefore(srv.response.step.session, srv.response.step.episode_id);
    handleStep(k, srv.response.step);
  }

  void onStep(int k, const quadruped_msgs::EnvStep& msg) {
    sims_[k]->heard = true;
    if (finished_) return;
    handleStep(k, msg);
  }

  // Every step of a sim whose episodes the learner runs, from its topic or a reset's answer, once.
  // Before the learner's first reset of it (and while its reset fails) a sim is not listened to.
  void handleStep(int k, const quadruped_msgs::EnvStep& msg) {
    Sim& sim = *sims_[k];
    if (!sim.active) return;
    const StepVerdict verdict = sim.stream.accept(msg.session, msg.episode_id, msg.step_index, msg.first, msg.last);
    if (verdict == StepVerdict::kStale) return;
    sim.awaiting = false;
    if (verdict == StepVerdict::kRestarted) {
      // A new sim process: the episode it was running is gone (the reset below starts a new one,
      // whose first step flushes the agent's episode as a truncation).
      ROS_WARN("%s: %s restarted (a new session); the agent's episode ends there and a new one starts (%lu restarts "
               "so far)",
               kNode, sim.name.c_str(), static_cast<unsigned long>(sim.stream.restarts()));
      startEpisode(k);
      return;
    }
    if (verdict == StepVerdict::kBroken) {
      // The next first step interrupts the agent's episode: the adder flushes it as a truncation,
      // so no transition joins the two.
      ROS_WARN("%s: %s: step %u of episode %lu does not follow the last step handled (a lost message?); "
               "that episode ends there (%lu so far)",
               kNode, sim.name.c_str(), msg.step_index, static_cast<unsigned long>(msg.episode_id),
               static_cast<unsigned long>(sim.stream.brokenEpisodes()));
      startEpisode(k);
      return;
    }
    feed(k, msg);
  }

  // Hands one step of sim k to the agent (its actor k) and publishes the answer.
  void feed(int k, const quadruped_msgs::EnvStep& msg) {
    Sim& sim = *sims_[k];
    const Eigen::VectorXf* action = nullptr;
    try {
      action = &agent_->observe(k, msg.observation.data(), static_cast<int>(msg.observation.size()), stepInfo(msg));
    } catch (const std::exception& e) {
      // A step the agent refuses (wrong size, NaN, bad flags) changes nothing; the episode is dropped.
      ROS_ERROR("%s: %s: refused step %u of episode %lu: %s; starting a new episode", kNode, sim.name.c_str(),
                msg.step_index, static_cast<unsigned long>(msg.episode_id), e.what());
      startEpisode(k);
      return;
    }
    if (!msg.last) {
      quadruped_msgs::Action answer;
      answer.header.stamp = msg.header.stamp;
      answer.episode_id = msg.episode_id;
      answer.step_index = msg.step_index;
      answer.action.assign(action->data(), action->data() + action->size());
      sim.action_pub.publish(answer);
      sim.answer = answer;
      sim.awaiting = true;
      sim.resent = false;
      sim.answered_at = ros::WallTime::now();
      return;
    }
    episodeEnded(k);
  }

  // After a last step of sim k: rows out, then stop, checkpoint, and its next episode.
  void episodeEnded(int k) {
    quadruped_mpo::StatisticsRow row;
    while (agent_->popRow(&row)) writeRow(row);
    if (budgetReached() && !agent_->evaluating()) {
      finish("the budget was reached");
      return;
    }
    if (g_shutdown_requested) {
      finish("shutdown requested");
      return;
    }
    bool restart_others = false;
    if (agent_->environmentSteps() >= next_checkpoint_) {
      // The agent saves between episodes only: the other sims' episodes end here (their steps so
      // far kept as truncated transitions) and start again after the save.
      restart_others = !agent_->betweenEpisodes();
      agent_->interruptEpisode();
      // A full disk or an unwritable directory must not end hours of training: the write is
      // atomic, so the previous checkpoint is still whole, and the next period tries again.
      try {
        save("periodic");
      } catch (const std::exception& e) {
        ROS_ERROR("%s: the periodic checkpoint failed: %s; %s keeps the previous checkpoint (if any), training goes on "
                  "and tries again in %d env steps",
                  kNode, e.what(), checkpoint_path_.c_str(), config_.checkpoint_every_steps);
      }
      next_checkpoint_ = nextCheckpointAfter(agent_->environmentSteps());
    }
    startEpisode(k);
    for (std::size_t j = 0; restart_others && j < sims_.size(); ++j) {
      if (static_cast<int>(j) != k && sims_[j]->active) startEpisode(static_cast<int>(j));
    }
  }

  // A row: CSV, progress line, statistics message.
  void writeRow(const quadruped_mpo::StatisticsRow& row) {
    curve_->writeRow(quadruped_mpo::statisticsValues(row));
    if (row.evaluation) {
      last_evaluation_return_ = row.evaluation_return;
    } else {
      last_episode_return_ = row.episode_return;
    }
    ROS_INFO("%s: episode %ld %s  env_steps %ld  grad_steps %ld  return %s  eval_return %s  grad_steps/s %s  replay %ld",
             kNode, static_cast<long>(row.episode), row.evaluation ? "eval " : "train", static_cast<long>(row.environment_steps),
             static_cast<long>(row.gradient_step), number(last_episode_return_).c_str(),
             number(last_evaluation_return_).c_str(), number(row.gradient_steps_per_second).c_str(),
             static_cast<long>(row.replay_size));
    if (row.skipped_updates > logged_skipped_updates_) {
      // A non-finite loss or gradient: the learner kept its parameters and skipped that update.
      ROS_WARN("%s: %ld update(s) skipped for a non-finite loss or gradient (%ld in all); parameters kept", kNode,
               static_cast<long>(row.skipped_updates - logged_skipped_updates_), static_cast<long>(row.skipped_updates));
      logged_skipped_updates_ = row.skipped_updates;
    }
    publishStatistics(row);
  }

  void publishStatistics(const quadruped_mpo::StatisticsRow& row) {
    quadruped_msgs::LearnerStatistics msg;
    msg.header.stamp = ros::Time::now();
    msg.condition = condition();
    msg.gradient_steps = static_cast<std::uint64_t>(row.gradient_step);
    msg.environment_steps = static_cast<std::uint64_t>(row.environment_steps);
    msg.episodes = static_cast<std::uint64_t>(row.episode);
    msg.episode_return = last_episode_return_;
    msg.evaluation_return = last_evaluation_return_;
    msg.critic_loss = row.critic_loss;
    msg.policy_loss = row.policy_loss;
    msg.kl_mean = row.kl_mean;
    msg.kl_stddev = row.kl_stddev;
    msg.kl_e_step = row.kl_e_step;
    msg.temperature = row.temperature;
    msg.alpha_mean = row.alpha_mean;
    msg.alpha_stddev = row.alpha_stddev;
    msg.q_mean = row.q_mean;
    msg.policy_mirror_error = row.policy_mirror_error;
    msg.gradient_steps_per_second = row.gradient_steps_per_second;
    msg.replay_size = static_cast<std::uint64_t>(row.replay_size);
    statistics_pub_.publish(msg);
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

  // A sim whose reset failed: try again. A lost answer (or step): send it again once; then start
  // a new episode there.
  void checkSim(int k) {
    Sim& sim = *sims_[k];
    if (!sim.active) {
      startEpisode(k);
      return;
    }
    if (!sim.awaiting || config_.answer_timeout <= 0) return;
    if ((ros::WallTime::now() - sim.answered_at).toSec() < config_.answer_timeout) return;
    if (!sim.resent) {
      ROS_WARN("%s: no step from %s for %.1f s after the answer to step %u of episode %lu; sending it again", kNode,
               sim.name.c_str(), config_.answer_timeout, sim.answer.step_index,
               static_cast<unsigned long>(sim.answer.episode_id));
      sim.action_pub.publish(sim.answer);
      sim.resent = true;
      sim.answered_at = ros::WallTime::now();
    } else {
      ROS_WARN("%s: still no step from %s; starting a new episode", kNode, sim.name.c_str());
      startEpisode(k);
    }
  }

  void save(const char* why) {
    const auto start = std::chrono::steady_clock::now();
    agent_->save(checkpoint_path_);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ROS_INFO("%s: %s checkpoint at episode %ld, %ld env steps, %ld gradient steps -> %s (%.2f s)", kNode, why,
             static_cast<long>(agent_->episodes()), static_cast<long>(agent_->environmentSteps()),
             static_cast<long>(agent_->gradientSteps()), checkpoint_path_.c_str(), seconds);
  }

  // The free-running schedule: the agent acts with a snapshot of the policy, so observe() on the
  // ROS thread never waits for these updates.
  void learnerLoop() {
    while (!stop_learner_) {
      // Before the replay holds min_replay_size transitions there is nothing to learn from yet.
      if (!agent_->learnerStep()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  void stopLearnerThread() {
    stop_learner_ = true;
    if (learner_thread_.joinable()) learner_thread_.join();
  }

  // The end: learner thread stopped, a running episode interrupted, checkpoint, done marker, ros::shutdown.
  void finish(const std::string& reason) {
    if (finished_) return;
    finished_ = true;
    stopLearnerThread();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
    bool saved = false;
    if (!agent_->betweenEpisodes()) {
      // The sims stop with us (Ctrl-C reaches the whole launch), so this episode cannot finish:
      // it ends here as an interrupted one, its steps kept as truncated transitions, and the
      // resumed run starts a new episode (the sim restarts at an episode boundary too).
      ROS_INFO("%s: stopped inside an episode (%ld env steps); it ends there as an interrupted episode", kNode,
               static_cast<long>(agent_->environmentSteps()));
      agent_->interruptEpisode();
    }
    try {
      save("final");
      saved = true;
    } catch (const std::exception& e) {
      ROS_ERROR("%s: the final checkpoint failed: %s; %s keeps the previous one (if any)", kNode, e.what(),
                checkpoint_path_.c_str());
    }
    const std::int64_t gradient_steps = agent_->gradientSteps() - start_gradient_steps_;
    const std::int64_t steps = agent_->environmentSteps() + agent_->evaluationSteps() - start_steps_;
    const std::int64_t copies = agent_->learner().augmentation().copies();
    std::ostringstream done;
    done << "reason=" << reason << "\ncheckpoint_saved=" << (saved ? "true" : "false")
         << "\ngradient_steps=" << agent_->gradientSteps() << "\nenvironment_steps=" << agent_->environmentSteps()
         << "\nevaluation_steps=" << agent_->evaluationSteps() << "\nepisodes=" << agent_->episodes()
         << "\ninterrupted_episodes=" << agent_->interruptedEpisodes() << "\nreplay_size=" << agent_->replaySize()
         << "\nmirrored_transitions=" << (copies - 1) * agent_->replaySize()
         << "\nlast_episode_return=" << last_episode_return_ << "\nlast_evaluation_return=" << last_evaluation_return_
         << "\nwall_seconds=" << wall << "\nenvironment_steps_per_second=" << (wall > 0 ? steps / wall : 0.0)
         << "\ngradient_steps_per_second=" << (wall > 0 ? gradient_steps / wall : 0.0) << '\n';
    try {
      quadruped_common::writeFileAtomically(config_.checkpoint_dir + "/" + quadruped_mpo::ExperimentFiles::kDone, done.str());
    } catch (const std::exception& e) {
      ROS_ERROR("%s: the done marker failed: %s", kNode, e.what());
    }
    ROS_INFO("%s: done (%s): %ld episodes, %ld env steps, %ld gradient steps, replay %ld (+%ld mirrored in each batch) "
             "in %.1f s (%.1f env steps/s, %.2f gradient steps/s); curve %s, checkpoint %s",
             kNode, reason.c_str(), static_cast<long>(agent_->episodes()), static_cast<long>(agent_->environmentSteps()),
             static_cast<long>(agent_->gradientSteps()), static_cast<long>(agent_->replaySize()),
             static_cast<long>((copies - 1) * agent_->replaySize()), wall, wall > 0 ? steps / wall : 0.0,
             wall > 0 ? gradient_steps / wall : 0.0, config_.csv_path.c_str(), checkpoint_path_.c_str());
    ros::shutdown();
  }

  ros::NodeHandle nh_;
  LearnerNodeConfig config_;
  quadruped_mpo::AgentConfig agent_config_;
  std::unique_ptr<quadruped_mpo::Agent> agent_;
  std::vector<std::unique_ptr<Sim>> sims_;
  std::unique_ptr<quadruped_common::CsvWriter> curve_;
  std::string checkpoint_path_;
  bool resumed_ = false;
  std::int64_t next_checkpoint_ = 0;   // env steps at which the next periodic checkpoint is due
  std::int64_t logged_skipped_updates_ = 0;
  double last_episode_return_ = std::numeric_limits<double>::quiet_NaN();
  double last_evaluation_return_ = std::numeric_limits<double>::quiet_NaN();
  bool started_ = false;   // the constructor got through its waits
  bool finished_ = false;
  ros::WallTime grace_start_;  // when a signal began waiting for the running episode

  std::chrono::steady_clock::time_point start_time_ = std::chrono::steady_clock::now();
  std::int64_t start_gradient_steps_ = 0;
  std::int64_t start_steps_ = 0;

  std::thread learner_thread_;
  std::atomic<bool> stop_learner_{false};

  ros::Publisher statistics_pub_;
  ros::WallTimer shutdown_timer_;
  ros::WallTimer statistics_timer_;
};

}  // namespace quadruped_mpo_node

int main(int argc, char** argv) {
  // Our own SIGINT handler: Ctrl-C asks the node to save before it shuts down.
  ros::init(argc, argv, "learner", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, quadruped_mpo_node::onSignal);
  std::signal(SIGTERM, quadruped_mpo_node::onSignal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::unique_ptr<quadruped_mpo_node::LearnerNode> node;
  try {
    node = std::make_unique<quadruped_mpo_node::LearnerNode>(nh, pnh);
  } catch (const std::exception& e) {
    if (quadruped_mpo_node::g_shutdown_requested) {
      ROS_INFO("learner: stopped before the run began (%s)", e.what());
      return 0;
    }
    ROS_FATAL("learner: %s", e.what());
    return 1;
  }
  ros::spin();
  node->stop();
  return 0;
}
