// One sim as the learner node sees it: its step topic, action topic and reset service, what of
// its step stream was handled, and the lockstep handshake's last answer (a lost message would hang
// a lockstep sim: the answer is sent again once, then the episode is given up), with the sim's
// outages (sim_watch.h) said in the log when they begin and end.
#pragma once

#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <ros/ros.h>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>

#include "sim_watch.h"
#include "step_stream.h"

namespace quadruped_mpo_node {

class SimChannel {
 public:
  // The sim in namespace ns below nh ("": nh's own); on_step gets every step of its topic.
  SimChannel(const ros::NodeHandle& nh, const std::string& ns, std::function<void(const quadruped_msgs::EnvStep&)> on_step);

  // Resets the sim (with seed when use_seed) and puts its answer, the episode's first step, in
  // *first; what the sim published before is stale from then on. False (logged, throttled) when
  // the service fails: the sim is inactive until a reset works.
  bool reset(bool use_seed, std::uint64_t seed, quadruped_msgs::EnvStep* first);
  // Publishes the action for step (its episode and index) and waits for the sim's next step.
  void answer(const quadruped_msgs::EnvStep& step, const Eigen::VectorXf& action);
  // A step arrived: nothing is awaited any more.
  void stepped() { watch_.stepped(); }

  // Called periodically: after timeout seconds (wall) without a step after an answer, sends it
  // again once (true); after as long again, returns false: the episode is given up (logged), start
  // a new one there.
  bool checkAnswer(double timeout);

  const std::string& name() const { return name_; }
  const quadruped_msgs::Action& lastAnswer() const { return answer_; }
  std::string ns() const { return nh_.getNamespace(); }
  bool heard() const { return heard_; }
  bool active() const { return active_; }
  StepStream& stream() { return stream_; }
  const SimWatch& watch() const { return watch_; }
  ros::Publisher& actions() { return action_pub_; }
  ros::ServiceClient& resetService() { return reset_; }

 private:
  ros::NodeHandle nh_;
  std::string name_;  // its step topic, for messages
  ros::Publisher action_pub_;
  ros::Subscriber step_sub_;
  ros::ServiceClient reset_;
  bool heard_ = false;   // a step arrived: the subscription is connected
  bool active_ = false;  // its last reset worked: its steps go to the agent
  StepStream stream_;
  quadruped_msgs::Action answer_;
  SimWatch watch_;
};

}  // namespace quadruped_mpo_node
