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
#include <memory>
#include <string>
#include <thread>

#include "sim_watch.h"
#include "step_stream.h"

namespace quadruped_mpo_node {

class SimChannel {
 public:
  // The sim in namespace ns below nh ("": nh's own); on_step gets every step of its topic.
  SimChannel(const ros::NodeHandle& nh, const std::string& ns, std::function<void(const quadruped_msgs::EnvStep&)> on_step);
  // Waits for a running reset's thread (after ros::shutdown its call returns at once).
  ~SimChannel();
  SimChannel(const SimChannel&) = delete;
  SimChannel& operator=(const SimChannel&) = delete;

  enum class ResetResult {
    kDone,     // *first holds the new episode's first step; what the sim published before is stale
    kPending,  // the sim has not answered yet: pollReset() later
    kFailed,   // the service failed (logged, throttled): the sim is inactive until a reset works
  };
  // Asks the sim for a reset (with seed when use_seed) in a thread of its own, and waits up to
  // wait seconds (wall; infinity: until it answers) for the answer, the episode's first step. A
  // sim out of reach holds its caller no longer than that: the call itself lasts until TCP gives
  // up. The sim is inactive (its steps ignored) while its reset runs. One reset at a time.
  ResetResult requestReset(bool use_seed, std::uint64_t seed, double wait, quadruped_msgs::EnvStep* first);
  // The answer of the running reset, if it came (kPending while it runs; kFailed when none runs).
  ResetResult pollReset(quadruped_msgs::EnvStep* first);
  bool resetPending() const { return pending_ != nullptr; }
  // requestReset waiting for the answer: true when it worked.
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
  double said_failure_at_ = 0;  // wall s of the last failed reset logged
  struct PendingReset;  // the running reset's request, answer and whether it came
  ResetResult finishReset(const PendingReset& reset, quadruped_msgs::EnvStep* first);
  std::shared_ptr<PendingReset> pending_;
  std::thread reset_thread_;
};

}  // namespace quadruped_mpo_node
