#include "graph_waits.h"

#include <quadruped_msgs/MirrorMap.h>

#include <stdexcept>

#include "mirror_from_message.h"

namespace quadruped_mpo_node {

void waitForSims(const std::vector<std::unique_ptr<SimChannel>>& sims, std::uint32_t action_listeners,
                 const std::atomic<bool>& stop) {
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  for (const auto& sim : sims) {
    waitFor(queue, stop, [&] { return sim->resetService().waitForExistence(ros::Duration(0.2)); }, 5.0,
            "the sim's reset service " + sim->resetService().getService() + " (start sim_node there)");
  }
  for (const auto& sim : sims) waitFor(queue, stop, [&] { return sim->heard(); }, 5.0, "a step on " + sim->name());
  for (const auto& sim : sims) {
    waitFor(queue, stop, [&] { return sim->actions().getNumSubscribers() >= action_listeners; }, 5.0,
            std::to_string(action_listeners) + " subscriber(s) to " + sim->actions().getTopic());
  }
}

std::optional<quadruped_mpo::MpoMirror> waitForMirrorMap(const ros::NodeHandle& parent, const std::string& topic_name,
                                                         int observation_dim, int action_dim,
                                                         const std::atomic<bool>& stop) {
  // A queue of its own: nothing else is handled before the learner exists.
  ros::CallbackQueue queue;
  ros::NodeHandle nh(parent);
  nh.setCallbackQueue(&queue);
  std::optional<quadruped_mpo::MpoMirror> mirror;
  const std::string topic = nh.resolveName(topic_name);
  const boost::function<void(const ros::MessageEvent<quadruped_msgs::MirrorMap const>&)> on_map =
      [&](const ros::MessageEvent<quadruped_msgs::MirrorMap const>& event) {
        try {
          mirror = mirrorFromMessage(*event.getMessage(), observation_dim, action_dim,
                                     topic + " (published by " + event.getPublisherName() + ")");
        } catch (const std::invalid_argument& e) {
          ROS_ERROR("%s: refused the %s; still waiting for a mirror map that fits", ros::this_node::getName().c_str(),
                    e.what());
        }
      };
  ros::Subscriber sub = nh.subscribe<quadruped_msgs::MirrorMap, const ros::MessageEvent<quadruped_msgs::MirrorMap const>&>(
      topic_name, 10, on_map);
  waitFor(&queue, stop, [&] { return mirror.has_value(); }, 5.0,
          "the mirror map on " + topic + " (start the symmetry node: roslaunch quadruped_launch symmetry.launch sim:=false)");
  if (mirror) {
    ROS_INFO("%s: mirror map from %s: %d observation and %d action entries", ros::this_node::getName().c_str(),
             topic.c_str(),
             static_cast<int>(mirror->observation.size()), static_cast<int>(mirror->action.size()));
  }
  return mirror;
}

}  // namespace quadruped_mpo_node
