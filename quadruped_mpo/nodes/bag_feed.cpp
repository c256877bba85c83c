#include "bag_feed.h"

#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <deque>
#include <map>
#include <stdexcept>
#include <utility>

#include "applied_action.h"
#include "env_step_info.h"
#include "step_stream.h"

namespace quadruped_mpo_node {

namespace {

using StepKey = std::pair<std::uint64_t, std::uint32_t>;  // (episode_id, step_index) an Action answers

}  // namespace

BagFeedCounts feedBag(const std::string& path, const std::string& step_topic, const std::string& action_topic,
                      quadruped_mpo::Agent* agent, const std::function<bool()>& after_episode) {
  BagFeedCounts counts;
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot read the bag '" + path + "': " + e.what());
  }

  // The answers first, in recording order per step (a resent answer is a second copy of the same).
  std::map<StepKey, std::deque<std::vector<float>>> answers;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(action_topic))) {
    const auto action = m.instantiate<quadruped_msgs::Action>();
    if (!action) continue;
    ++counts.actions_read;
    answers[{action->episode_id, action->step_index}].emplace_back(action->action.begin(), action->action.end());
  }

  // The steps in order, through the learner's filter; every step but a last one needs its answer.
  StepStream stream;
  bool cut = false;  // the agent's episode was cut (a missing answer): wait for the next first step
  std::uint32_t answered_step = 0;  // the step the last taken answer answered, and its values
  std::vector<double> answer;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(step_topic))) {
    const auto msg = m.instantiate<quadruped_msgs::EnvStep>();
    if (!msg) continue;
    ++counts.steps_read;
    const StepVerdict verdict = stream.accept(msg->session, msg->episode_id, msg->step_index, msg->first, msg->last);
    if (verdict == StepVerdict::kStale) {
      ++counts.stale_steps;
      continue;
    }
    if (verdict == StepVerdict::kBroken || verdict == StepVerdict::kRestarted) {
      // Live, the learner resets the sim here; the reset's first step follows in the bag and
      // interrupts the agent's episode, so no transition joins the two.
      ++counts.broken_episodes;
      continue;
    }
    if (cut && verdict != StepVerdict::kFirst) continue;
    cut = false;
    auto found = answers.find({msg->episode_id, msg->step_index});
    const bool answered = found != answers.end() && !found->second.empty();
    if (msg->first && !msg->last && !answered) {
      // An episode nobody answered: the sim's own first one before the learner's reset (live, the
      // learner skips it too), or a reset the bag ends after. The agent never starts it.
      ++counts.unanswered_starts;
      cut = true;
      continue;
    }
    quadruped_mpo::StepInfo info = stepInfo(*msg);
    info.foreign_action =
        !msg->first &&
        !foreignAnswer(msg->applied_by, msg->applied_step_index, msg->applied_action, answered_step, answer).empty();
    try {
      agent->observe(msg->observation.data(), static_cast<int>(msg->observation.size()), info);
    } catch (const std::exception&) {
      ++counts.refused_steps;  // as live: the step changes nothing, its episode is dropped
      cut = true;
      continue;
    }
    ++counts.steps_fed;
    if (info.foreign_action) ++counts.foreign_steps;
    if (msg->last) {
      ++counts.episodes_ended;
      if (!after_episode()) break;
      continue;
    }
    // The action taken after this step, as recorded.
    if (!answered) {
      ++counts.missing_actions;
      cut = true;  // the next transition is unknown: the episode ends at its last complete one
      continue;
    }
    const std::vector<float> taken = std::move(found->second.front());
    found->second.pop_front();
    // Resent copies of the same answer (the learner's lost-message retry) are not another step's.
    while (!found->second.empty() && found->second.front() == taken) found->second.pop_front();
    answered_step = msg->step_index;
    answer.assign(taken.begin(), taken.end());
    try {
      agent->setTakenAction(taken.data(), static_cast<int>(taken.size()));
    } catch (const std::invalid_argument&) {
      ++counts.missing_actions;
      cut = true;
    }
  }
  bag.close();
  if (counts.steps_read == 0) throw std::runtime_error("the bag '" + path + "' holds no step on " + step_topic);
  return counts;
}

}  // namespace quadruped_mpo_node
