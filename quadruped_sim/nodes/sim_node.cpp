// Puts the MuJoCo Move environment on the ROS graph. lockstep: one environment step per action
// that answers the latest step (training, tests, recording); paced: a fixed real-time rate with
// the latest valid action held (watching in rviz; by hand, a std_msgs/Float64MultiArray on
// command, refused while Actions drive the sim). Each step says what was applied to reach it
// (EnvStep.applied_by, applied_action). rosrun quadruped_sim sim_node --help lists the parameters;
// pace, publish_rate and episode_steps change while it runs (dynamic_reconfigure, cfg/Sim.cfg).
// The physics is quadruped_move_env's; this node only moves messages, and the ROS-free ActionGate,
// SimClock and episodeSeed hold its logic.
#include <dynamic_reconfigure/server.h>
#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/RefusedActions.h>
#include <quadruped_msgs/Reset.h>
#include <quadruped_msgs/Step.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_srvs/Empty.h>

#include <fstream>
#include <random>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "env_step_message.h"
#include "quadruped_sim/SimConfig.h"
#include "quadruped_sim/action_gate.h"
#include "quadruped_common/node_main.h"
#include "quadruped_common/param_reader.h"
#include "quadruped_sim/move_env.h"
#include "quadruped_sim/seed_sequence.h"
#include "quadruped_sim/sim_clock.h"
#include "robot_topics.h"
#include "sim_node_params.h"

namespace quadruped_sim {

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

// An answer the sim applies, and who gave it (EnvStep's applied_* fields).
struct Answer {
  std::vector<double> action;
  uint8_t by = quadruped_msgs::EnvStep::APPLIED_NONE;
  uint32_t step_index = 0;  // APPLIED_ACTION: the step it answered
};

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh) {
    readParameters(pnh);
    // The environment: quadruped_move_env does all the physics.
    MoveEnvConfig env_config;
    env_config.task = parseTask(config_.task);
    env_config.model_path = config_.model;
    env_config.episode_steps = config_.episode_steps;
    env_config.action_space = parseActionSpace(config_.action_space.c_str());
    env_ = std::make_unique<MoveEnv>(env_config);
    mode_ = parseSimMode(config_.mode);
    gate_ = std::make_unique<ActionGate>(mode_, MoveEnv::kActionSize);
    clock_ = std::make_unique<SimClock>(env_->model()->opt.timestep * env_config.physics_steps_per_control);
    held_.action.assign(MoveEnv::kActionSize, 0.0);
    publishRobotDescription();

    // Topics (relative, so that sims can run side by side in namespaces).
    RobotTopicsConfig topics;
    topics.world_frame = config_.world_frame;
    topics.base_frame = config_.base_frame;
    topics.frame_prefix = config_.frame_prefix;
    topics.urdf_source = "parameter " + nh_.resolveName("robot_description");
    nh_.getParam("robot_description", topics.urdf);
    if (config_.publish_robot) robot_ = std::make_unique<RobotTopics>(nh_, env_->model(), topics);
    step_pub_ = nh_.advertise<quadruped_msgs::EnvStep>("step", 100, /*latch=*/true);
    refused_pub_ = nh_.advertise<quadruped_msgs::RefusedActions>("refused_actions", 1, /*latch=*/true);
    // What each observation value is, once (latched): a user reads a step by it.
    layout_pub_ = nh_.advertise<quadruped_msgs::ObservationLayout>("observation_layout", 1, /*latch=*/true);
    layout_pub_.publish(toObservationLayoutMsg(env_->layout()));
    if (config_.publish_clock) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    action_sub_ = nh_.subscribe("action", 10, &SimNode::onAction, this, ros::TransportHints().tcpNoDelay());
    command_sub_ = nh_.subscribe("command", 10, &SimNode::onCommand, this);
    reset_srv_ = nh_.advertiseService("reset", &SimNode::onReset, this);
    step_srv_ = nh_.advertiseService("step", &SimNode::onStep, this);
    pause_srv_ = nh_.advertiseService("pause", &SimNode::onPause, this);
    unpause_srv_ = nh_.advertiseService("unpause", &SimNode::onUnpause, this);
    publishRefused();
    // The live settings, starting at the parameters' values.
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<SimConfig>>(reconfigure_mutex_, ros::NodeHandle("~"));
    SimConfig live;
    live.pace = config_.pace;
    live.publish_rate = config_.publish_rate;
    live.episode_steps = config_.episode_steps;
    reconfigure_->updateConfig(live);
    reconfigure_->setCallback([this](SimConfig& settings, uint32_t level) { onReconfigure(settings, level); });
    if (config_.idle_rate > 0.0) {
      idle_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / config_.idle_rate), &SimNode::onIdleTick, this);
    }

    // The first episode starts now, or once enough subscribers listen (so a recorder misses nothing).
    if (config_.wait_for_subscribers > 0) {
      ROS_INFO("sim_node: waiting for %d subscribers to %s", config_.wait_for_subscribers,
               step_pub_.getTopic().c_str());
      wait_timer_ = nh_.createWallTimer(ros::WallDuration(0.01), &SimNode::onWaitTick, this);
    } else {
      begin();
    }
  }

 private:
  void readParameters(ros::NodeHandle& pnh) {
    quadruped_common::ParamReader reader(pnh, "sim_node");
    forEachSimParam(config_, reader);
    reader.warnUnknown();
    reader.logSummary();
    config_.validate();
  }

  // robot_description from the URDF unless a launch file already set it.
  void publishRobotDescription() {
    if (nh_.hasParam("robot_description")) {
      ROS_INFO("sim_node: robot_description already set; not replacing it with %s", config_.urdf.c_str());
      return;
    }
    try {
      nh_.setParam("robot_description", readFile(config_.urdf));
      ROS_INFO("sim_node: robot_description set from %s", config_.urdf.c_str());
    } catch (const std::exception& e) {
      ROS_WARN("sim_node: no robot_description (%s); the sim runs, rviz cannot draw the robot", e.what());
    }
  }

  // Stops waiting for subscribers and, in paced mode, starts the clock of the pace.
  void startRunning() {
    started_ = true;
    wait_timer_.stop();
    if (mode_ == SimMode::kPaced) {
      pace_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / config_.pace), &SimNode::onPaceTick, this);
    }
  }

  void begin() {
    startRunning();
    startEpisode(false, 0);
  }

  void onWaitTick(const ros::WallTimerEvent&) {
    if (step_pub_.getNumSubscribers() < static_cast<uint32_t>(config_.wait_for_subscribers)) return;
    ROS_INFO("sim_node: %u subscribers to %s, starting", step_pub_.getNumSubscribers(), step_pub_.getTopic().c_str());
    begin();
  }

  // dynamic_reconfigure: pace and publish_rate at once; episode_steps from the next episode on,
  // refused while Actions drive the sim (the change is undone in config, which the server sends
  // back, and the reason logged).
  void onReconfigure(SimConfig& live, uint32_t) {
    if (live.pace != config_.pace) {
      ROS_INFO("sim_node: ~pace %g -> %g steps per second%s", config_.pace, live.pace,
               mode_ == SimMode::kPaced ? "" : " (used in paced mode only)");
      config_.pace = live.pace;
      if (pace_timer_.isValid()) pace_timer_.setPeriod(ros::WallDuration(1.0 / config_.pace));
    }
    if (live.publish_rate != config_.publish_rate) {
      ROS_INFO("sim_node: ~publish_rate %g -> %g Hz", config_.publish_rate, live.publish_rate);
      config_.publish_rate = live.publish_rate;
    }
    if (live.episode_steps != config_.episode_steps) {
      if (action_sub_.getNumPublishers() > 0) {
        ROS_WARN("sim_node: refused ~episode_steps = %d (it stays %d): %u node(s) drive this sim by Action on %s, "
                 "and a learner's run keeps the episode length it started with; stop them, or restart the sim "
                 "with episode_steps:=%d",
                 live.episode_steps, config_.episode_steps, action_sub_.getNumPublishers(),
                 action_sub_.getTopic().c_str(), live.episode_steps);
        live.episode_steps = config_.episode_steps;
      } else {
        ROS_INFO("sim_node: ~episode_steps %d -> %d from the next episode on (episode %lu keeps %d)",
                 config_.episode_steps, live.episode_steps, static_cast<unsigned long>(episode_id_),
                 env_->episodeLimit());
        config_.episode_steps = live.episode_steps;
        env_->setEpisodeSteps(config_.episode_steps);
      }
    }
  }

  // Resets the environment for the next episode (seed given, or the next of the sequence).
  void startEpisode(bool use_seed, uint64_t seed) {
    if (have_episode_) ++episode_id_;
    have_episode_ = true;
    seed_ = use_seed ? seed : episodeSeed(static_cast<uint64_t>(config_.seed), episode_id_);
    step_ = env_->reset(seed_);
    clock_->beginEpisode(env_->data()->time);
    // A learner's held action answered the last episode; a command by hand holds until replaced.
    if (has_command_) {
      held_ = command_;
    } else {
      held_ = Answer();
      held_.action.assign(MoveEnv::kActionSize, 0.0);
    }
    has_pending_ = false;
    ROS_DEBUG("sim_node: episode %lu, seed %lu", static_cast<unsigned long>(episode_id_),
              static_cast<unsigned long>(seed_));
    publish(step_, true, nullptr);
  }

  // One environment step with the answer's action (already checked).
  void advance(const Answer& answer) {
    const std::vector<double>& action = answer.action;
    try {
      env_->step(&step_, action.data(), static_cast<int>(action.size()));
    } catch (const std::exception& e) {
      // The gate checks what the library checks; reaching this is a bug, not bad input.
      ROS_ERROR("sim_node: the environment refused a checked action: %s", e.what());
      return;
    }
    if (step_.end_reason == EndReason::kDiverged) {
      ROS_WARN("sim_node: episode %lu diverged at step %d: %s", static_cast<unsigned long>(episode_id_),
               step_.step_index, step_.message.c_str());
    }
    publish(step_, false, &answer);
  }

  // Lockstep's answer to the latest step: a step, or after a last step the next episode.
  void answer(const Answer& answer) {
    if (last_msg_.last) {
      startEpisode(false, 0);
    } else {
      advance(answer);
    }
  }

  // Publishes the bundled step (applied: what reached it; null for a first step), /clock and (at
  // publish_rate) the robot topics.
  void publish(const TimeStep& step, bool force_robot, const Answer* applied) {
    // A diverged step's mjData is not the episode's (MuJoCo resets a bad state, its time to 0, and
    // SimClock refuses a stamp that goes back): it keeps the last stamp, and the robot topics the
    // last pose they drew.
    const bool diverged = step.end_reason == EndReason::kDiverged;
    const ros::Time stamp = ros::Time().fromSec(diverged ? clock_->last() : clock_->stamp(env_->data()->time));
    toEnvStepMsg(step, episode_id_, seed_, stamp, &last_msg_);
    last_msg_.session = session_;
    last_msg_.applied_by = applied ? applied->by : quadruped_msgs::EnvStep::APPLIED_NONE;
    last_msg_.applied_step_index = applied ? applied->step_index : 0;
    if (applied) {
      last_msg_.applied_action = applied->action;
    } else {
      last_msg_.applied_action.clear();
    }
    gate_->published(last_msg_.episode_id, last_msg_.step_index);
    step_pub_.publish(last_msg_);
    if (config_.publish_clock) {
      rosgraph_msgs::Clock clock;
      clock.clock = stamp;
      clock_pub_.publish(clock);
    }
    const ros::WallTime now = ros::WallTime::now();
    last_step_publish_ = now;
    last_diverged_ = diverged;
    if (diverged || !robot_) return;
    if (force_robot || config_.publish_rate <= 0.0 || (now - last_robot_publish_).toSec() >= 1.0 / config_.publish_rate) {
      last_robot_publish_ = now;
      robot_->publish(env_->data(), stamp);
    }
  }

  void publishRefused() {
    const RefusalCounts& c = gate_->counts();
    quadruped_msgs::RefusedActions msg;
    msg.header.stamp = ros::Time().fromSec(clock_->last());
    msg.count = c.total;
    msg.last_reason = c.last_reason;
    msg.wrong_size = c.wrong_size;
    msg.not_finite = c.not_finite;
    msg.stale = c.stale;
    msg.not_published = c.not_published;
    msg.driven = c.driven;
    refused_pub_.publish(msg);
  }

  void refuse(const GateVerdict& verdict) {
    if (verdict.refusal == Refusal::kDriven) {
      ROS_WARN_THROTTLE(1.0, "sim_node: refused a command on %s: %s (%u node(s) publish on %s); %lu refused so far",
                        command_sub_.getTopic().c_str(), verdict.reason.c_str(), action_sub_.getNumPublishers(),
                        action_sub_.getTopic().c_str(), static_cast<unsigned long>(gate_->counts().total));
    } else {
      ROS_ERROR_THROTTLE(1.0, "sim_node: refused an action (%s): %s; %lu refused so far", toString(verdict.refusal),
                         verdict.reason.c_str(), static_cast<unsigned long>(gate_->counts().total));
    }
    ROS_DEBUG("sim_node: refused an action: %s", verdict.reason.c_str());
    publishRefused();
  }

  void onAction(const quadruped_msgs::Action::ConstPtr& msg) {
    const GateVerdict verdict = gate_->check(msg->episode_id, msg->step_index, msg->action.data(),
                                             static_cast<int>(msg->action.size()));
    if (!verdict.accepted()) {
      refuse(verdict);
      return;
    }
    Answer answer;
    answer.action = msg->action;
    answer.by = quadruped_msgs::EnvStep::APPLIED_ACTION;
    answer.step_index = msg->step_index;
    take(answer);
  }

  // A command has no step id: it answers the latest step (lockstep) or becomes the held action
  // (paced); refused while a node answers the steps by Action (ActionGate::checkCommand).
  void onCommand(const std_msgs::Float64MultiArray::ConstPtr& msg) {
    const GateVerdict verdict = gate_->checkCommand(msg->data.data(), static_cast<int>(msg->data.size()),
                                                    action_sub_.getNumPublishers() > 0);
    if (!verdict.accepted()) {
      refuse(verdict);
      return;
    }
    if (!started_) {
      ROS_WARN_THROTTLE(1.0, "sim_node: command ignored: no episode has started yet (waiting for subscribers)");
      return;
    }
    Answer answer;
    answer.action = msg->data;
    answer.by = quadruped_msgs::EnvStep::APPLIED_COMMAND;
    take(answer);
  }

  // An accepted answer: held (paced; a command is held across episodes), kept until unpause
  // (lockstep, paused: the step it answers stays the latest one), or the answer to the step.
  void take(const Answer& answer) {
    if (mode_ == SimMode::kPaced) {
      held_ = answer;
      has_command_ = answer.by == quadruped_msgs::EnvStep::APPLIED_COMMAND;
      if (has_command_) command_ = answer;
    } else if (paused_) {
      pending_ = answer;
      has_pending_ = true;
    } else {
      has_pending_ = false;
      this->answer(answer);
    }
  }

  // While no step goes out (waiting for an action, paused): /clock and the robot topics of the
  // unchanged state again, with the clock moved on (tf ignores a repeated stamp), so that a viewer
  // that starts late, or robot_state_publisher, still gets the robot. Paused with a frozen clock:
  // /clock again at the paused step's time only (late viewers get the robot when they connect).
  void onIdleTick(const ros::WallTimerEvent&) {
    if (!started_ || last_diverged_) return;
    const double period = 1.0 / config_.idle_rate;
    if ((ros::WallTime::now() - last_step_publish_).toSec() < 0.999 * period) return;
    if (paused_ && !config_.clock_runs_while_paused) {
      if (config_.publish_clock) {
        rosgraph_msgs::Clock clock;
        clock.clock = ros::Time().fromSec(clock_->last());
        clock_pub_.publish(clock);
      }
      return;
    }
    const ros::Time stamp = ros::Time().fromSec(clock_->idle(period));
    if (config_.publish_clock) {
      rosgraph_msgs::Clock clock;
      clock.clock = stamp;
      clock_pub_.publish(clock);
    }
    if (robot_) robot_->publish(env_->data(), stamp);
  }

  void onPaceTick(const ros::WallTimerEvent&) {
    if (paused_) return;
    answer(held_);
  }

  bool onReset(quadruped_msgs::Reset::Request& req, quadruped_msgs::Reset::Response& res) {
    if (!started_) startRunning();
    startEpisode(req.use_seed, req.seed);
    res.step = last_msg_;
    return true;
  }

  bool onStep(quadruped_msgs::Step::Request& req, quadruped_msgs::Step::Response& res) {
    if (!started_) {
      res.accepted = false;
      res.error = "no episode has started yet (waiting for subscribers); call reset first";
      return true;
    }
    const GateVerdict verdict = gate_->checkValues(req.action.data(), static_cast<int>(req.action.size()));
    res.accepted = verdict.accepted();
    res.error = verdict.reason;
    if (verdict.accepted()) {
      has_pending_ = false;
      Answer answer;
      answer.action = req.action;
      answer.by = quadruped_msgs::EnvStep::APPLIED_STEP;
      this->answer(answer);
    } else {
      refuse(verdict);
    }
    res.step = last_msg_;
    return true;
  }

  bool onPause(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    paused_ = true;
    const bool frozen = !config_.clock_runs_while_paused;
    if (robot_) robot_->setFrozen(frozen);
    ROS_INFO("sim_node: paused at %.3f s sim time (%s)", clock_->last(),
             frozen ? "the clock stands still" : "~clock_runs_while_paused: the clock moves on");
    return true;
  }

  bool onUnpause(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    paused_ = false;
    if (robot_) robot_->setFrozen(false);
    ROS_INFO("sim_node: unpaused");
    if (has_pending_) {
      has_pending_ = false;
      answer(pending_);
    }
    return true;
  }

  ros::NodeHandle nh_;
  SimNodeConfig config_;
  SimMode mode_ = SimMode::kLockstep;
  std::unique_ptr<MoveEnv> env_;
  std::unique_ptr<ActionGate> gate_;
  std::unique_ptr<SimClock> clock_;
  std::unique_ptr<RobotTopics> robot_;

  // Drawn at start: episode_id counts from 0 again after a restart, so a learner needs this to
  // tell a restarted sim's episode 0 from a leftover of the old one.
  const uint64_t session_ = (uint64_t{std::random_device{}()} << 32) | std::random_device{}();
  bool started_ = false;
  bool have_episode_ = false;
  uint64_t episode_id_ = 0;
  uint64_t seed_ = 0;
  TimeStep step_;                       // the latest step (storage reused)
  quadruped_msgs::EnvStep last_msg_;
  Answer held_;     // paced: applied at every tick
  Answer pending_;  // lockstep while paused: applied at unpause
  Answer command_;  // paced: the last command, held across episodes
  bool has_command_ = false;
  bool has_pending_ = false;
  bool paused_ = false;
  ros::WallTime last_robot_publish_;
  ros::WallTime last_step_publish_;
  bool last_diverged_ = false;

  ros::Publisher step_pub_;
  ros::Publisher refused_pub_;
  ros::Publisher layout_pub_;
  ros::Publisher clock_pub_;
  ros::Subscriber action_sub_;
  ros::Subscriber command_sub_;
  ros::ServiceServer reset_srv_;
  ros::ServiceServer step_srv_;
  ros::ServiceServer pause_srv_;
  ros::ServiceServer unpause_srv_;
  ros::WallTimer wait_timer_;
  ros::WallTimer pace_timer_;
  ros::WallTimer idle_timer_;
  boost::recursive_mutex reconfigure_mutex_;  // the server's (its updateConfig and callbacks)
  std::unique_ptr<dynamic_reconfigure::Server<SimConfig>> reconfigure_;
};

}  // namespace quadruped_sim

int main(int argc, char** argv) {
  return quadruped_common::runNode<quadruped_sim::SimNode>(argc, argv, "sim_node", quadruped_sim::simNodeHelp);
}
