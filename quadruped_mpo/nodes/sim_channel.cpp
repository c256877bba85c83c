#include "sim_channel.h"

#include <quadruped_msgs/Reset.h>

namespace quadruped_mpo_node {

namespace {
double now() { return ros::WallTime::now().toSec(); }
}  // namespace

SimChannel::SimChannel(const ros::NodeHandle& nh, const std::string& ns,
                       std::function<void(const quadruped_msgs::EnvStep&)> on_step)
    : nh_(ns.empty() ? nh : ros::NodeHandle(nh, ns)) {
  name_ = nh_.resolveName("step");
  action_pub_ = nh_.advertise<quadruped_msgs::Action>("action", 10);
  reset_ = nh_.serviceClient<quadruped_msgs::Reset>("reset");
  // A paced sim steps on while this connects: its steps are ignored until the first reset.
  step_sub_ = nh_.subscribe<quadruped_msgs::EnvStep>(
      "step", 1000,
      [this, on_step](const quadruped_msgs::EnvStep::ConstPtr& msg) {
        heard_ = true;
        on_step(*msg);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
}

bool SimChannel::reset(bool use_seed, std::uint64_t seed, quadruped_msgs::EnvStep* first) {
  quadruped_msgs::Reset srv;
  srv.request.use_seed = use_seed;
  srv.request.seed = seed;
  if (!reset_.call(srv)) {
    ROS_ERROR_THROTTLE(5.0, "%s: the reset service %s failed (is the sim running? is its host reachable?); trying again",
                       ros::this_node::getName().c_str(), reset_.getService().c_str());
    watch_.resetFailed(now());
    active_ = false;
    return false;
  }
  const quadruped_msgs::EnvStep& step = srv.response.step;
  const double outage = watch_.resetWorked(now());
  if (outage >= 0) {
    ROS_WARN("%s: %s answers again after %.1f s out of reach (%lu failed resets): a new episode starts there "
             "(%lu outages, %lu episodes given up, %lu failed resets so far)",
             ros::this_node::getName().c_str(), name_.c_str(), outage,
             static_cast<unsigned long>(watch_.outageFailedResets()), static_cast<unsigned long>(watch_.outages()),
             static_cast<unsigned long>(watch_.timeouts()), static_cast<unsigned long>(watch_.failedResets()));
  }
  active_ = true;
  // What the sim published before this reset (its own first episode, a leftover) is stale now.
  if (stream_.skipBefore(step.session, step.episode_id)) {
    ROS_WARN("%s: %s restarted (its reset answers in a new session); the episode it was running ends there (%lu "
             "restarts so far)",
             ros::this_node::getName().c_str(), name_.c_str(), static_cast<unsigned long>(stream_.restarts()));
  }
  *first = step;
  return true;
}

void SimChannel::answer(const quadruped_msgs::EnvStep& step, const Eigen::VectorXf& action) {
  answer_.header.stamp = step.header.stamp;
  answer_.episode_id = step.episode_id;
  answer_.step_index = step.step_index;
  answer_.action.assign(action.data(), action.data() + action.size());
  action_pub_.publish(answer_);
  watch_.answered(now());
}

bool SimChannel::checkAnswer(double timeout) {
  switch (watch_.check(now(), timeout)) {
    case SimWatch::Check::kFine:
      return true;
    case SimWatch::Check::kResend:
      ROS_WARN("%s: no step from %s for %.1f s after the answer to step %u of episode %lu; sending it again",
               ros::this_node::getName().c_str(), name_.c_str(), timeout, answer_.step_index,
               static_cast<unsigned long>(answer_.episode_id));
      action_pub_.publish(answer_);
      return true;
    case SimWatch::Check::kGiveUp:
      break;
  }
  ROS_WARN("%s: still no step from %s %.1f s after sending the answer to step %u of episode %lu again: that episode "
           "ends there as interrupted (no transition joins it to what comes after) and the sim is reset (%lu episodes "
           "given up so far)",
           ros::this_node::getName().c_str(), name_.c_str(), timeout, answer_.step_index,
           static_cast<unsigned long>(answer_.episode_id), static_cast<unsigned long>(watch_.timeouts()));
  return false;
}

}  // namespace quadruped_mpo_node
