// Drives a lockstep sim: answers every step it receives with the next action of a seeded
// sequence, as fast as the sim answers back. For recording bags, demos and the benchmark.
#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <ros/ros.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "quadruped_common/param_reader.h"
#include "node_main.h"
#include "quadruped_sim/move_env.h"
#include "quadruped_sim/seed_sequence.h"

namespace quadruped_sim {

// Every private parameter of the driver, with its default.
struct LockstepDriverConfig {
  int seed = 0;                    // of the action sequence
  int steps = 0;                   // steps to answer, then stop (0: no limit)
  double action_low = -1.0;        // actions uniform in [action_low, action_high); the sim clips
  double action_high = 1.0;
  int wait_for_subscribers = 1;    // answer only once this many subscribers listen to action (a recorder too)
  double max_rate = 0.0;           // answers per second at most (0: as fast as the sim); a recorder's
                                   // queue holds 100 messages, so recording wants a few hundred at most
  bool shutdown_when_done = true;  // leave the graph after steps answers

  // Throws std::invalid_argument naming the first bad parameter and its value.
  void validate() const {
    if (seed < 0) throw std::invalid_argument("~seed = " + std::to_string(seed) + " is negative");
    if (steps < 0) throw std::invalid_argument("~steps = " + std::to_string(steps) + " is negative");
    if (!(std::isfinite(action_low) && std::isfinite(action_high) && action_low < action_high)) {
      throw std::invalid_argument("~action_low = " + std::to_string(action_low) +
                                  ", ~action_high = " + std::to_string(action_high) + " is not a range");
    }
    if (!(std::isfinite(max_rate) && max_rate >= 0.0)) {
      throw std::invalid_argument("~max_rate = " + std::to_string(max_rate) + " is negative");
    }
    if (wait_for_subscribers < 1) {
      throw std::invalid_argument("~wait_for_subscribers = " + std::to_string(wait_for_subscribers) +
                                  " must be at least 1 (the sim)");
    }
  }
};

class LockstepDriver {
 public:
  LockstepDriver(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    quadruped_common::ParamReader reader(pnh, "lockstep_driver");
    reader.read("seed", &config_.seed);
    reader.read("steps", &config_.steps);
    reader.read("action_low", &config_.action_low);
    reader.read("action_high", &config_.action_high);
    reader.read("wait_for_subscribers", &config_.wait_for_subscribers);
    reader.read("shutdown_when_done", &config_.shutdown_when_done);
    reader.read("max_rate", &config_.max_rate);
    reader.warnUnknown();
    reader.logSummary();
    config_.validate();
    actions_ = std::make_unique<SeededActions>(static_cast<uint64_t>(config_.seed), MoveEnv::kActionSize,
                                               config_.action_low, config_.action_high);
    action_pub_ = nh.advertise<quadruped_msgs::Action>("action", 10);
    step_sub_ = nh.subscribe("step", 10, &LockstepDriver::onStep, this, ros::TransportHints().tcpNoDelay());
    // Steps that arrive before the sim (and a recorder) listen to action wait here.
    wait_timer_ = nh.createWallTimer(ros::WallDuration(0.01), &LockstepDriver::onWaitTick, this);
    rate_timer_ = nh.createWallTimer(ros::WallDuration(1.0), &LockstepDriver::onRateTick, this, /*oneshot=*/true,
                                     /*autostart=*/false);
  }

 private:
  bool connected() const { return action_pub_.getNumSubscribers() >= static_cast<uint32_t>(config_.wait_for_subscribers); }

  void onStep(const quadruped_msgs::EnvStep::ConstPtr& msg) {
    latest_ = msg;
    if (connected()) answerLatest();
  }

  void onWaitTick(const ros::WallTimerEvent&) {
    if (!connected()) return;
    wait_timer_.stop();
    if (latest_) answerLatest();
  }

  void onRateTick(const ros::WallTimerEvent&) { answerLatest(); }

  void answerLatest() {
    if (done_ || !latest_) return;
    // A repeated step (the latched one after a reconnect) is answered only once.
    if (answered_ && latest_->episode_id == answered_episode_ && latest_->step_index == answered_step_) return;
    // At max_rate, an early step waits for its turn.
    const ros::WallTime now = ros::WallTime::now();
    if (config_.max_rate > 0.0 && answers_ > 0 && now < last_answer_ + ros::WallDuration(1.0 / config_.max_rate)) {
      rate_timer_.stop();
      rate_timer_.setPeriod(last_answer_ + ros::WallDuration(1.0 / config_.max_rate) - now);
      rate_timer_.start();
      return;
    }
    last_answer_ = now;
    if (answers_ == 0) start_ = ros::WallTime::now();
    quadruped_msgs::Action action;
    action.header.stamp = latest_->header.stamp;
    action.episode_id = latest_->episode_id;
    action.step_index = latest_->step_index;
    action.action = actions_->next();
    action_pub_.publish(action);
    answered_ = true;
    answered_episode_ = latest_->episode_id;
    answered_step_ = latest_->step_index;
    ++answers_;
    if (config_.steps > 0 && answers_ >= static_cast<uint64_t>(config_.steps)) finish();
  }

  void finish() {
    done_ = true;
    const double seconds = (ros::WallTime::now() - start_).toSec();
    ROS_INFO("lockstep_driver: answered %lu steps in %.3f s (%.0f steps/s)", static_cast<unsigned long>(answers_),
             seconds, seconds > 0 ? answers_ / seconds : 0.0);
    if (config_.shutdown_when_done) ros::shutdown();
  }

  LockstepDriverConfig config_;
  std::unique_ptr<SeededActions> actions_;
  ros::Publisher action_pub_;
  ros::Subscriber step_sub_;
  ros::WallTimer wait_timer_;
  ros::WallTimer rate_timer_;
  ros::WallTime last_answer_;
  quadruped_msgs::EnvStep::ConstPtr latest_;
  bool answered_ = false;
  uint64_t answered_episode_ = 0;
  uint32_t answered_step_ = 0;
  uint64_t answers_ = 0;
  bool done_ = false;
  ros::WallTime start_;
};

}  // namespace quadruped_sim

namespace quadruped_sim {

std::string lockstepDriverHelp() {
  const LockstepDriverConfig d;
  return quadruped_common::NodeHelp(
             "quadruped_sim", "lockstep_driver",
             "Answers every step of a lockstep sim (topic step) with the next action of a seeded uniform\n"
             "sequence on topic action, as fast as the sim answers (benchmarks, recordings, demos).")
      .param("seed", std::to_string(d.seed), "seed of the action sequence (>= 0)")
      .param("steps", std::to_string(d.steps), "steps to answer, then stop (0: no limit)")
      .param("action_low", std::to_string(d.action_low), "actions are uniform in [action_low, action_high)")
      .param("action_high", std::to_string(d.action_high), "(the sim clips them to the control ranges)")
      .param("wait_for_subscribers", std::to_string(d.wait_for_subscribers),
             "answer only once this many listen to action (the sim, and a recorder: 2)")
      .param("max_rate", std::to_string(d.max_rate), "answers per second at most (0: no limit)")
      .param("shutdown_when_done", d.shutdown_when_done ? "true" : "false", "leave the graph after ~steps answers")
      .note("A bad value (wrong type, negative, an empty range) ends the node at start-up naming the parameter.")
      .text();
}

}  // namespace quadruped_sim

int main(int argc, char** argv) {
  return quadruped_sim::runNode<quadruped_sim::LockstepDriver>(argc, argv, "lockstep_driver",
                                                                quadruped_sim::lockstepDriverHelp());
}
