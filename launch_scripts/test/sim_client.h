// A lockstep client of one sim_node for the rostests: collects its steps and refusal counts,
// answers steps, and waits (spinning the global queue, with a timeout) for what a test expects.
#pragma once

#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/RefusedActions.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <cmath>
#include <string>
#include <vector>

#include "quadruped_sim/move_env.h"

namespace quadruped_launch_test {

// Spins until done() holds or timeout seconds (wall) pass; returns done().
template <typename Done>
bool spinUntil(Done done, double timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (!done() && ros::ok() && ros::WallTime::now() < end) {
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
  }
  return done();
}

// Spins for seconds (wall), for checks that nothing arrives.
inline void spinFor(double seconds) {
  spinUntil([] { return false; }, seconds);
}

class SimClient {
 public:
  // ns: the sim's namespace ("" for the test's own).
  explicit SimClient(const std::string& ns = "") : nh_(ns) {
    action_pub_ = nh_.advertise<quadruped_msgs::Action>("action", 10);
    step_sub_ = nh_.subscribe("step", 2000, &SimClient::onStep, this, ros::TransportHints().tcpNoDelay());
    refused_sub_ = nh_.subscribe("refused_actions", 100, &SimClient::onRefused, this);
  }

  // The sim listens to our actions (subscribers: the sim and any recorder) and its latched
  // latest step and refusal count have arrived.
  bool waitConnected(unsigned action_subscribers = 1, double timeout = 30.0) {
    return spinUntil([&] { return action_pub_.getNumSubscribers() >= action_subscribers && !steps_.empty() && refused_; },
                     timeout);
  }

  // Publishes action as the answer to (episode_id, step_index).
  void send(uint64_t episode_id, uint32_t step_index, const std::vector<double>& action) {
    quadruped_msgs::Action msg;
    msg.episode_id = episode_id;
    msg.step_index = step_index;
    msg.action = action;
    action_pub_.publish(msg);
  }

  // Answers the latest step received.
  void answer(const std::vector<double>& action) { send(latest().episode_id, latest().step_index, action); }

  // Answers the latest step and waits for the next one; false on timeout.
  bool stepWith(const std::vector<double>& action, double timeout = 10.0) {
    const size_t before = steps_.size();
    answer(action);
    return waitForSteps(before + 1, timeout);
  }

  bool waitForSteps(size_t count, double timeout = 10.0) {
    return spinUntil([&] { return steps_.size() >= count; }, timeout);
  }

  bool waitForRefused(uint64_t count, double timeout = 10.0) {
    return spinUntil([&] { return refused_ && refused_->count >= count; }, timeout);
  }

  const quadruped_msgs::EnvStep& latest() const { return *steps_.back(); }
  const std::vector<quadruped_msgs::EnvStep::ConstPtr>& steps() const { return steps_; }
  const quadruped_msgs::RefusedActions& refused() const { return *refused_; }
  uint32_t actionSubscribers() const { return action_pub_.getNumSubscribers(); }

 private:
  void onStep(const quadruped_msgs::EnvStep::ConstPtr& msg) { steps_.push_back(msg); }
  void onRefused(const quadruped_msgs::RefusedActions::ConstPtr& msg) { refused_ = msg; }

  ros::NodeHandle nh_;
  ros::Publisher action_pub_;
  ros::Subscriber step_sub_;
  ros::Subscriber refused_sub_;
  std::vector<quadruped_msgs::EnvStep::ConstPtr> steps_;
  quadruped_msgs::RefusedActions::ConstPtr refused_;
};

// Counts the entries where msg differs from the library's step (observation as float32, reward
// exactly, flags) and describes the first difference in *why.
inline int differences(const quadruped_msgs::EnvStep& msg, const quadruped_sim::TimeStep& step, std::string* why) {
  int count = 0;
  const auto note = [&](const std::string& what) {
    if (count++ == 0) *why = what;
  };
  if (msg.observation.size() != step.observation.size()) {
    note("observation has " + std::to_string(msg.observation.size()) + " values, the library " +
         std::to_string(step.observation.size()));
    return count;
  }
  for (size_t i = 0; i < step.observation.size(); ++i) {
    if (msg.observation[i] != static_cast<float>(step.observation[i])) {
      note("observation[" + std::to_string(i) + "] = " + std::to_string(msg.observation[i]) + ", the library " +
           std::to_string(step.observation[i]));
    }
  }
  if (msg.reward != step.reward) note("reward " + std::to_string(msg.reward) + ", the library " + std::to_string(step.reward));
  if (msg.discount != step.discount) note("discount differs");
  if (static_cast<int>(msg.step_index) != step.step_index) note("step_index differs");
  if (msg.first != step.first || msg.last != step.last || msg.truncated != step.truncated) note("flags differ");
  return count;
}

}  // namespace quadruped_launch_test
