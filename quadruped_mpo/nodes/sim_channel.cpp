#include "sim_channel.h"

#include <quadruped_msgs/Reset.h>

namespace quadruped_mpo_node {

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
  awaiting_ = false;
  if (!reset_.call(srv)) {
    ROS_ERROR_THROTTLE(5.0, "%s: the reset service %s failed (is the sim running?); trying again",
                       ros::this_node::getName().c_str(), reset_.getService().c_str());
    active_ = false;
    return false;
  }
  active_ = true;
  // What the sim published before this reset (its own first episode, a leftover) is stale now.
  stream_.skipBefore(srv.response.step.session, srv.response.step.episode_id);
  *first = srv.response.step;
  return true;
}

void SimChannel::answer(const quadruped_msgs::EnvStep& step, const Eigen::VectorXf& action) {
  answer_.header.stamp = step.header.stamp;
  answer_.episode_id = step.episode_id;
  answer_.step_index = step.step_index;
  answer_.action.assign(action.data(), action.data() + action.size());
  action_pub_.publish(answer_);
  awaiting_ = true;
  resent_ = false;
  answered_at_ = ros::WallTime::now();
}

bool SimChannel::checkAnswer(double timeout) {
  if (!awaiting_ || timeout <= 0) return true;
  if ((ros::WallTime::now() - answered_at_).toSec() < timeout) return true;
  if (resent_) {
    ROS_WARN("%s: still no step from %s; starting a new episode", ros::this_node::getName().c_str(), name_.c_str());
    return false;
  }
  ROS_WARN("%s: no step from %s for %.1f s after the answer to step %u of episode %lu; sending it again",
           ros::this_node::getName().c_str(), name_.c_str(), timeout, answer_.step_index,
           static_cast<unsigned long>(answer_.episode_id));
  action_pub_.publish(answer_);
  resent_ = true;
  answered_at_ = ros::WallTime::now();
  return true;
}

}  // namespace quadruped_mpo_node
