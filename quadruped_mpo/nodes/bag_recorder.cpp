#include "bag_recorder.h"

#include <ros/console.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>

#include <stdexcept>

namespace quadruped_mpo_node {

namespace {

std_msgs::String text(const std::string& s) {
  std_msgs::String msg;
  msg.data = s;
  return msg;
}

}  // namespace

BagRecorder::BagRecorder(const std::string& path, const std::string& settings, const std::string& robot_description)
    : path_(path), settings_(settings), robot_description_(robot_description) {
  try {
    bag_.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot write the bag ~record_bag = '" + path + "': " + e.what());
  }
  open_ = true;
  ROS_INFO("learner: recording every step and action it handles -> %s", path.c_str());
}

BagRecorder::~BagRecorder() {
  try {
    close();
  } catch (const std::exception& e) {
    ROS_ERROR("learner: closing the bag %s failed: %s", path_.c_str(), e.what());
  }
}

ros::Time BagRecorder::recordTime(const ros::Time& fallback) {
  ros::Time t = ros::Time::now();
  if (t.isZero()) t = fallback;
  if (t < last_time_) t = last_time_;
  if (t < ros::TIME_MIN) t = ros::TIME_MIN;  // a bag refuses time 0
  last_time_ = t;
  return t;
}

void BagRecorder::writeHeader(const ros::Time& time) {
  if (header_written_) return;
  header_written_ = true;
  bag_.write(kSettingsTopic, time, text(settings_));
  if (!robot_description_.empty()) bag_.write(kRobotDescriptionTopic, time, text(robot_description_));
}

void BagRecorder::step(const std::string& topic, const quadruped_msgs::EnvStep& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::Time t = recordTime(msg.header.stamp);
  writeHeader(t);
  bag_.write(topic, t, msg);
  ++steps_;
}

void BagRecorder::action(const std::string& topic, const quadruped_msgs::Action& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::Time t = recordTime(ros::Time());
  writeHeader(t);
  bag_.write(topic, t, msg);
  ++actions_;
}

void BagRecorder::recordTopics(ros::NodeHandle& nh, const std::vector<std::string>& topics) {
  for (const std::string& name : topics) {
    if (name.empty()) continue;
    const std::string topic = nh.resolveName(name);
    ros::SubscribeOptions options;
    options.topic = topic;
    options.queue_size = 1000;
    options.md5sum = ros::message_traits::md5sum<topic_tools::ShapeShifter>();
    options.datatype = ros::message_traits::datatype<topic_tools::ShapeShifter>();
    options.helper = boost::make_shared<
        ros::SubscriptionCallbackHelperT<const ros::MessageEvent<topic_tools::ShapeShifter const>&>>(
        [this, topic](const ros::MessageEvent<topic_tools::ShapeShifter const>& event) { onTopic(topic, event); });
    options.callback_queue = &queue_;
    subscribers_.push_back(nh.subscribe(options));
    topics_.push_back(topic);
  }
  if (topics_.empty()) return;
  spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
  spinner_->start();
  std::string names;
  for (const std::string& topic : topics_) names += (names.empty() ? "" : ", ") + topic;
  ROS_INFO("learner: ... and %s as they arrive", names.c_str());
}

void BagRecorder::onTopic(const std::string& topic, const ros::MessageEvent<topic_tools::ShapeShifter const>& event) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!open_) return;
  const ros::Time t = recordTime(ros::Time());
  writeHeader(t);
  bag_.write(topic, t, *event.getConstMessage(), event.getConnectionHeaderPtr());
  ++others_;
}

void BagRecorder::close() {
  // The recorded topics' thread first: nothing writes while the bag closes.
  if (spinner_) spinner_->stop();
  for (ros::Subscriber& subscriber : subscribers_) subscriber.shutdown();
  subscribers_.clear();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!open_) return;
  writeHeader(recordTime(ros::Time()));
  open_ = false;
  bag_.close();
  ROS_INFO("learner: bag %s closed: %lu steps, %lu actions, %lu messages of the recorded topics", path_.c_str(),
           static_cast<unsigned long>(steps_), static_cast<unsigned long>(actions_), static_cast<unsigned long>(others_));
}

std::string bagSettings(const std::string& path) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot read the bag '" + path + "': " + e.what());
  }
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(BagRecorder::kSettingsTopic))) {
    const auto msg = m.instantiate<std_msgs::String>();
    if (msg) return msg->data;
  }
  return {};
}

}  // namespace quadruped_mpo_node
