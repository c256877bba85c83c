#include "sim_channel.h"

#include <quadruped_msgs/Reset.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>

namespace quadruped_mpo_node {

namespace {
double now() { return ros::WallTime::now().toSec(); }
}  // namespace

SimChannel::SimChannel(const ros::NodeHandle& nh, const std::string& ns,
                       std::function<void(const quadruped_msgs::EnvStep&)> on_step)
    : nh_(ns.empty() ? nh : ros::NodeHandle(nh, ns)) {
  name_ = nh_.resolveName("step");
  // A sim that subscribes while its step awaits our answer (a new sim process connecting after
  // the reset that found it) missed that answer: it gets it on connecting, alone.
  action_pub_ = nh_.advertise<quadruped_msgs::Action>(
      "action", 10, [this](const ros::SingleSubscriberPublisher& subscriber) {
        if (watch_.awaiting()) subscriber.publish(answer_);
      });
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

struct SimChannel::PendingReset {
  std::mutex mutex;
  std::condition_variable answered;
  bool done = false;
  bool ok = false;
  quadruped_msgs::Reset srv;
};

SimChannel::~SimChannel() {
  if (reset_thread_.joinable()) reset_thread_.join();
}

SimChannel::ResetResult SimChannel::requestReset(bool use_seed, std::uint64_t seed, double wait,
                                                 quadruped_msgs::EnvStep* first) {
  if (pending_) return pollReset(first);
  if (reset_thread_.joinable()) reset_thread_.join();  // the last call's thread, finished
  active_ = false;
  auto pending = std::make_shared<PendingReset>();
  pending->srv.request.use_seed = use_seed;
  pending->srv.request.seed = seed;
  ros::ServiceClient client = reset_;
  reset_thread_ = std::thread([pending, client]() mutable {
    const bool ok = client.call(pending->srv);
    std::lock_guard<std::mutex> lock(pending->mutex);
    pending->ok = ok;
    pending->done = true;
    pending->answered.notify_all();
  });
  pending_ = pending;
  {
    std::unique_lock<std::mutex> lock(pending->mutex);
    if (std::isinf(wait)) {
      pending->answered.wait(lock, [&] { return pending->done; });
    } else if (wait > 0) {
      pending->answered.wait_for(lock, std::chrono::duration<double>(wait), [&] { return pending->done; });
    }
  }
  return pollReset(first);
}

SimChannel::ResetResult SimChannel::pollReset(quadruped_msgs::EnvStep* first) {
  if (!pending_) return ResetResult::kFailed;
  {
    std::lock_guard<std::mutex> lock(pending_->mutex);
    if (!pending_->done) return ResetResult::kPending;
  }
  const std::shared_ptr<PendingReset> done = std::move(pending_);
  pending_.reset();
  reset_thread_.join();
  return finishReset(*done, first);
}

bool SimChannel::reset(bool use_seed, std::uint64_t seed, quadruped_msgs::EnvStep* first) {
  return requestReset(use_seed, seed, std::numeric_limits<double>::infinity(), first) == ResetResult::kDone;
}

SimChannel::ResetResult SimChannel::finishReset(const PendingReset& reset, quadruped_msgs::EnvStep* first) {
  if (!reset.ok) {
    watch_.resetFailed(now());
    // Said at an outage's first failure, then every 5 s of wall time (sim time runs faster).
    if (watch_.outageFailedResets() == 1 || now() - said_failure_at_ >= 5.0) {
      said_failure_at_ = now();
      ROS_ERROR("%s: the reset service %s failed (is the sim running? is its host reachable?); trying again (%lu "
                "failed in this outage, %.1f s out of reach)",
                ros::this_node::getName().c_str(), reset_.getService().c_str(),
                static_cast<unsigned long>(watch_.outageFailedResets()), now() - watch_.outageStart());
    }
    active_ = false;
    return ResetResult::kFailed;
  }
  const quadruped_msgs::EnvStep& step = reset.srv.response.step;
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
  return ResetResult::kDone;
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
