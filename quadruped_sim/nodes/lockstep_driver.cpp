// Drives a lockstep sim: answers every step it receives with the next action of a seeded
// sequence, as fast as the sim answers back. For recording bags, demos and the benchmark.
#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <ros/ros.h>

#include <memory>
#include <string>

#include "lockstep_driver_params.h"
#include "quadruped_common/node_main.h"
#include "quadruped_common/param_reader.h"
#include "quadruped_sim/move_env.h"
#include "quadruped_sim/seed_sequence.h"

namespace quadruped_sim {

class LockstepDriver {
 public:
  LockstepDriver(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    quadruped_common::ParamReader reader(pnh, "lockstep_driver");
    forEachLockstepDriverParam(config_, reader);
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

int main(int argc, char** argv) {
  return quadruped_common::runNode<quadruped_sim::LockstepDriver>(argc, argv, "lockstep_driver",
                                                                   quadruped_sim::lockstepDriverHelp);
}
