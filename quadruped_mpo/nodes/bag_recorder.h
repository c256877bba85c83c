// The learner's own recording of what it trained on (~record_bag): every step it handled and every
// action it sent, written by the learner itself with the rosbag C++ API, so that nothing is lost
// under load (a separate `rosbag record` drops what its queue cannot hold). The bag also carries
// the run's settings.yaml text (/learner/settings, settings_file.h) and the robot_description, so
// that `train_from_bag --bag FILE --output-dir DIR` repeats the run with no
// other option; with recordTopics (~record_topics: /clock, tf, joint states) `rosbag play --clock`
// replays the run in rviz. Records are stamped with ROS time (sim time under /use_sim_time, as
// `rosbag record` stamps them), never going back, so the bag's time is the run's sim time.
#pragma once

#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace quadruped_mpo_node {

class BagRecorder {
 public:
  static constexpr const char* kSettingsTopic = "/learner/settings";
  static constexpr const char* kRobotDescriptionTopic = "/robot_description";

  // Opens path for writing (std::runtime_error naming it when it cannot) and writes the run's
  // settings text and, when not empty, the robot description.
  BagRecorder(const std::string& path, const std::string& settings, const std::string& robot_description);
  ~BagRecorder();

  void step(const std::string& topic, const quadruped_msgs::EnvStep& msg);
  void action(const std::string& topic, const quadruped_msgs::Action& msg);
  // Also records every message of topics (resolved in nh's namespace, any type) as it arrives,
  // on a thread of its own, so that the learner's gradient steps hold none of them up; a topic's
  // connection header goes with it (a latched /tf_static plays back latched). Empty names are
  // skipped. Call once.
  void recordTopics(ros::NodeHandle& nh, const std::vector<std::string>& topics);
  // Closes the bag (idempotent); logs what it holds.
  void close();

  std::uint64_t steps() const { return steps_; }
  std::uint64_t actions() const { return actions_; }

 private:
  // The record's time: ROS time (fallback while it is still 0, i.e. no /clock yet), never before
  // the last record's. Under mutex_.
  ros::Time recordTime(const ros::Time& fallback);
  // The run's settings and robot description, once, at the first record's time (so that
  // the bag starts where the run does in sim time). Under mutex_.
  void writeHeader(const ros::Time& time);
  void onTopic(const std::string& topic, const ros::MessageEvent<topic_tools::ShapeShifter const>& event);

  std::mutex mutex_;  // the bag and the counters: steps and actions come from the node's thread,
                      // the recorded topics from the spinner's
  rosbag::Bag bag_;
  std::string path_;
  bool open_ = false;
  bool header_written_ = false;
  std::string settings_, robot_description_;
  ros::Time last_time_;
  std::uint64_t steps_ = 0;
  std::uint64_t actions_ = 0;
  std::uint64_t others_ = 0;  // messages of the recorded topics
  std::vector<std::string> topics_;
  ros::CallbackQueue queue_;
  std::vector<ros::Subscriber> subscribers_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

// The settings text a learner bag carries (empty when it has none: a `rosbag record` bag).
std::string bagSettings(const std::string& path);

}  // namespace quadruped_mpo_node
