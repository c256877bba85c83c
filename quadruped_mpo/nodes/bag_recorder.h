// The learner's own recording of what it trained on (~record_bag): every step it handled and every
// action it sent, written by the learner itself with the rosbag C++ API, so that nothing is lost
// under load (a separate `rosbag record` drops what its queue cannot hold). The bag also carries
// the run's train_move arguments (/learner/arguments), its config.txt (/learner/config) and the
// robot_description, so that `train_from_bag --bag FILE --output-dir DIR` repeats the run with no
// other option and `rosbag play` can feed rviz.
#pragma once

#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <rosbag/bag.h>

#include <cstdint>
#include <string>
#include <vector>

namespace quadruped_mpo_node {

class BagRecorder {
 public:
  static constexpr const char* kArgumentsTopic = "/learner/arguments";
  static constexpr const char* kConfigTopic = "/learner/config";
  static constexpr const char* kRobotDescriptionTopic = "/robot_description";

  // Opens path for writing (std::runtime_error naming it when it cannot) and writes the run's
  // arguments (one per line), its config text and, when not empty, the robot description.
  BagRecorder(const std::string& path, const std::vector<std::string>& arguments, const std::string& config,
              const std::string& robot_description);
  ~BagRecorder();

  void step(const std::string& topic, const quadruped_msgs::EnvStep& msg);
  void action(const std::string& topic, const quadruped_msgs::Action& msg);
  // Closes the bag (idempotent); logs what it holds.
  void close();

  std::uint64_t steps() const { return steps_; }
  std::uint64_t actions() const { return actions_; }

 private:
  rosbag::Bag bag_;
  std::string path_;
  bool open_ = false;
  std::uint64_t steps_ = 0;
  std::uint64_t actions_ = 0;
};

// The train_move arguments a learner bag carries (empty when it has none: a `rosbag record` bag).
std::vector<std::string> bagArguments(const std::string& path);

}  // namespace quadruped_mpo_node
