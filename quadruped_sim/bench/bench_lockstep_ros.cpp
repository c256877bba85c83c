// Lockstep steps per second of the sim node over ROS (loopback TCP: step topic out, action topic
// back, and the step service) against quadruped_move_env in-process, with the same seeded actions.
// Run by bench_lockstep_ros.sh, which starts a roscore on a free port and a sim_node.
#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/Step.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "quadruped_sim/move_env.h"
#include "quadruped_sim/seed_sequence.h"

namespace {

using quadruped_sim::MoveEnv;
using quadruped_sim::SeededActions;

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The library alone: steps with auto-reset, as the sim node does them.
double inProcess(int steps, uint64_t seed) {
  quadruped_sim::MoveEnvConfig config;
  MoveEnv env(config);
  SeededActions actions(seed, MoveEnv::kActionSize);
  std::vector<double> action(MoveEnv::kActionSize);
  quadruped_sim::TimeStep step = env.reset(seed);
  // Warm caches and branch predictors first, as the ROS runs are warm too.
  for (int i = 0; i < 200; ++i) env.step(&step, actions.next().data(), MoveEnv::kActionSize);
  step = env.reset(seed);
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    actions.next(action.data());
    if (step.last) {
      step = env.reset(seed + i);
    } else {
      env.step(&step, action.data(), MoveEnv::kActionSize);
    }
  }
  return steps / seconds(start);
}

// Answers every step on the topic with the next action until steps have come back.
class TopicDriver {
 public:
  TopicDriver(ros::NodeHandle& nh, uint64_t seed) : actions_(seed, MoveEnv::kActionSize) {
    pub_ = nh.advertise<quadruped_msgs::Action>("action", 10);
    sub_ = nh.subscribe("step", 10, &TopicDriver::onStep, this, ros::TransportHints().tcpNoDelay());
  }

  // Waits for the connections and the latched latest step; false on timeout.
  bool connect(double timeout) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::ok() && ros::WallTime::now() < end && (pub_.getNumSubscribers() < 1 || !latest_)) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
    }
    return pub_.getNumSubscribers() >= 1 && latest_;
  }

  double run(int steps) {
    received_ = 0;
    const auto start = std::chrono::steady_clock::now();
    answer();
    while (ros::ok() && received_ < steps) ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.1));
    return received_ / seconds(start);
  }

 private:
  void onStep(const quadruped_msgs::EnvStep::ConstPtr& msg) {
    latest_ = msg;
    ++received_;
    answer();
  }

  void answer() {
    if (!latest_) return;
    quadruped_msgs::Action action;
    action.episode_id = latest_->episode_id;
    action.step_index = latest_->step_index;
    action.action = actions_.next();
    pub_.publish(action);
  }

  SeededActions actions_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  quadruped_msgs::EnvStep::ConstPtr latest_;
  int received_ = 0;
};

// The step service, one persistent connection.
double viaService(ros::NodeHandle& nh, int steps, uint64_t seed) {
  ros::ServiceClient client = nh.serviceClient<quadruped_msgs::Step>("step", /*persistent=*/true);
  if (!client.waitForExistence(ros::Duration(10.0))) return 0.0;
  SeededActions actions(seed, MoveEnv::kActionSize);
  quadruped_msgs::Step srv;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    srv.request.action = actions.next();
    if (!client.call(srv) || !srv.response.accepted) {
      std::fprintf(stderr, "bench_lockstep_ros: step service call %d failed: %s\n", i, srv.response.error.c_str());
      return 0.0;
    }
  }
  return steps / seconds(start);
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "bench_lockstep_ros");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  int steps = 5000;
  int seed = 0;
  pnh.param("steps", steps, steps);
  pnh.param("seed", seed, seed);

  // The library before and after the ROS runs: the spread shows how busy the machine was.
  const double library = inProcess(steps, static_cast<uint64_t>(seed));

  TopicDriver driver(nh, static_cast<uint64_t>(seed));
  if (!driver.connect(30.0)) {
    std::fprintf(stderr, "bench_lockstep_ros: no sim_node answered on %s within 30 s\n",
                 ros::names::resolve("step").c_str());
    return 1;
  }
  const double topics = driver.run(steps);
  const double service = viaService(nh, steps, static_cast<uint64_t>(seed));
  const double library_after = inProcess(steps, static_cast<uint64_t>(seed));

  std::printf("lockstep steps per second, %d steps each (Move walk, 4 physics steps of 5 ms per step)\n", steps);
  std::printf("  library in-process (before)  %10.0f steps/s  (%7.1f us/step)\n", library, 1e6 / library);
  std::printf("  library in-process (after)   %10.0f steps/s  (%7.1f us/step)\n", library_after, 1e6 / library_after);
  std::printf("  sim_node over ROS, topics    %10.0f steps/s  (%7.1f us/step)\n", topics, 1e6 / topics);
  std::printf("  sim_node over ROS, service   %10.0f steps/s  (%7.1f us/step)\n", service, service > 0 ? 1e6 / service : 0.0);
  const double best_library = library > library_after ? library : library_after;
  std::printf("  ROS overhead per step (topics, against the faster library run): %.1f us\n",
              1e6 / topics - 1e6 / best_library);
  return 0;
}
