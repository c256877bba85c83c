#include "bag_recorder.h"

#include <ros/console.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>

#include <sstream>
#include <stdexcept>

namespace quadruped_mpo_node {

namespace {

// Wall time: under /clock (use_sim_time) ros::Time::now() is 0 before the first tick, which a bag
// refuses; the order of the records is what train_from_bag reads.
ros::Time stamp() {
  const ros::WallTime now = ros::WallTime::now();
  return ros::Time(now.sec, now.nsec);
}

std_msgs::String text(const std::string& s) {
  std_msgs::String msg;
  msg.data = s;
  return msg;
}

}  // namespace

BagRecorder::BagRecorder(const std::string& path, const std::vector<std::string>& arguments, const std::string& config,
                         const std::string& robot_description)
    : path_(path) {
  try {
    bag_.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot write the bag ~record_bag = '" + path + "': " + e.what());
  }
  open_ = true;
  std::string joined;
  for (const std::string& argument : arguments) joined += argument + "\n";
  bag_.write(kArgumentsTopic, stamp(), text(joined));
  bag_.write(kConfigTopic, stamp(), text(config));
  if (!robot_description.empty()) bag_.write(kRobotDescriptionTopic, stamp(), text(robot_description));
  ROS_INFO("learner: recording every step and action it handles -> %s", path.c_str());
}

BagRecorder::~BagRecorder() {
  try {
    close();
  } catch (const std::exception& e) {
    ROS_ERROR("learner: closing the bag %s failed: %s", path_.c_str(), e.what());
  }
}

void BagRecorder::step(const std::string& topic, const quadruped_msgs::EnvStep& msg) {
  bag_.write(topic, stamp(), msg);
  ++steps_;
}

void BagRecorder::action(const std::string& topic, const quadruped_msgs::Action& msg) {
  bag_.write(topic, stamp(), msg);
  ++actions_;
}

void BagRecorder::close() {
  if (!open_) return;
  open_ = false;
  bag_.close();
  ROS_INFO("learner: bag %s closed: %lu steps, %lu actions", path_.c_str(), static_cast<unsigned long>(steps_),
           static_cast<unsigned long>(actions_));
}

std::vector<std::string> bagArguments(const std::string& path) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot read the bag '" + path + "': " + e.what());
  }
  std::vector<std::string> arguments;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(BagRecorder::kArgumentsTopic))) {
    const auto msg = m.instantiate<std_msgs::String>();
    if (!msg) continue;
    std::istringstream lines(msg->data);
    for (std::string line; std::getline(lines, line);) arguments.push_back(line);
    break;
  }
  return arguments;
}

}  // namespace quadruped_mpo_node
