// sim_node's private parameters: the config with its defaults, the table that names each one
// once (read, --help, checks: quadruped_common/param_table.h), and the help text. ROS-free.
#pragma once

#include <stdexcept>
#include <string>

#include "quadruped_common/node_help.h"
#include "quadruped_common/param_table.h"
#include "quadruped_sim/action_gate.h"
#include "quadruped_sim/action_mapping.h"
#include "quadruped_sim/move_env.h"

namespace quadruped_sim {

// Every private parameter of the node, with its default (forEachSimParam says what each means).
struct SimNodeConfig {
  std::string task = "walk";
  int seed = 0;
  std::string model = defaultModelPath();
  std::string urdf = defaultUrdfPath();
  std::string mode = "lockstep";
  std::string action_space = toString(MoveEnvConfig().action_space);
  double pace = 1000.0 / 30.0;  // the paper's data-limited regime
  int episode_steps = 1000;
  double publish_rate = 0.0;
  bool publish_clock = true;
  bool publish_robot = true;
  double idle_rate = 0.0;
  bool clock_runs_while_paused = false;
  std::string world_frame = "odom";      // REP 105's odom: ground truth never drifts
  std::string base_frame = "base_link";  // the URDF's root link, odom's child
  std::string frame_prefix;
  int wait_for_subscribers = 0;

  // Throws std::invalid_argument naming the first bad parameter and its value.
  void validate() const;
};

// The table: each parameter's name, meaning and own check, in --help's order.
template <typename Config, typename Visitor>
void forEachSimParam(Config& c, Visitor&& visit) {
  using quadruped_common::ParamCheck;
  using quadruped_common::ParamInfo;
  visit(ParamInfo{"task", "walk | run"}, c.task);
  visit(ParamInfo{"seed", "base of the episode seed sequence (>= 0)", ParamCheck::kNonNegative}, c.seed);
  visit(ParamInfo{"model", "MJCF of the robot", ParamCheck::kNotEmpty},
        c.model);
  visit(ParamInfo{"urdf", "URDF for robot_description (unless already set)"}, c.urdf);
  visit(ParamInfo{"mode", "lockstep (one step per action) | paced (~pace steps per second)"}, c.mode);
  visit(ParamInfo{"action_space", "canonical ([-1, 1] spans each actuator's range) | raw (clipped)"}, c.action_space);
  visit(ParamInfo{"pace", "paced: environment steps per second (the paper's 1000 per 30 s)", ParamCheck::kPositive},
        c.pace);
  visit(ParamInfo{"episode_steps", "steps per episode (> 0)", ParamCheck::kPositive}, c.episode_steps);
  visit(ParamInfo{"publish_rate", "Hz (wall) of the robot topics and tf; 0: every step", ParamCheck::kNonNegative},
        c.publish_rate);
  visit(ParamInfo{"publish_clock", "publish /clock (one sim per master)"}, c.publish_clock);
  visit(ParamInfo{"publish_robot",
                  "publish the robot topics: joint_states, tf, odom, imu, torso_velocity, foot_force (off for\n"
                  "      headless training: the learner reads step only)"},
        c.publish_robot);
  visit(ParamInfo{"idle_rate",
                  "Hz (wall): while a lockstep sim waits for its action, republish /clock and the robot topics,\n"
                  "      the clock moved on by 1/idle_rate each time, so a late rviz draws the robot (0: never); while\n"
                  "      paused, /clock again at the paused step's time",
                  ParamCheck::kNonNegative},
        c.idle_rate);
  visit(ParamInfo{"clock_runs_while_paused",
                  "false: sim time stands still while paused (/clock at the paused step; a node that subscribes\n"
                  "      to tf or joint_states then gets the frozen robot, the URDF's joints included); true: it\n"
                  "      moves on at idle_rate as while waiting"},
        c.clock_runs_while_paused);
  visit(ParamInfo{"world_frame", "fixed frame of tf and odom (REP 105's odom: ground truth, no drift)",
                  ParamCheck::kNotEmpty},
        c.world_frame);
  visit(ParamInfo{"base_frame", "the robot's base frame, the URDF's root link (REP 105's base_link)",
                  ParamCheck::kNotEmpty},
        c.base_frame);
  visit(ParamInfo{"frame_prefix", "prefix of the robot's frames (side-by-side sims, e.g. a/)"}, c.frame_prefix);
  visit(ParamInfo{"wait_for_subscribers", "hold the first step until this many listen to step (a recorder)",
                  ParamCheck::kNonNegative},
        c.wait_for_subscribers);
}

inline void SimNodeConfig::validate() const {
  forEachSimParam(*this, quadruped_common::ParamChecker());
  // The string parameters by name: a bad one says which parameter holds it.
  const auto parse = [](const char* name, const auto& parser) {
    try {
      parser();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("parameter ~" + std::string(name) + ": " + e.what());
    }
  };
  parse("task", [&] { parseTask(task); });
  parse("mode", [&] { parseSimMode(mode); });
  parse("action_space", [&] { parseActionSpace(action_space.c_str()); });
}

// --help: what the node does, then the table with the defaults.
inline std::string simNodeHelp() {
  quadruped_common::NodeHelp help(
      "quadruped_sim", "sim_node",
      "The MuJoCo Move environment on the ROS graph. Publishes step (quadruped_msgs/EnvStep, latched),\n"
      "observation_layout (latched, once: the name of each observation value), refused_actions, /clock\n"
      "and, with ~publish_robot, joint_states, tf odom -> base_link, odom (nav_msgs/Odometry, ground truth),\n"
      "imu, torso_velocity, foot_force/<leg>. Subscribes to action\n"
      "(quadruped_msgs/Action answering a step) and command (std_msgs/Float64MultiArray: 12 values,\n"
      "no step id; paced: held, lockstep: answers the latest step; refused while a node answers the steps\n"
      "by Action, e.g. a learner). Each step says what reached it (applied_by, applied_action).\n"
      "Services reset, step, pause, unpause.");
  const SimNodeConfig defaults;
  forEachSimParam(defaults, help);
  return help
      .note("A bad value (wrong type, unknown task/mode/action_space, a negative rate) ends the node at\n"
            "start-up with an error naming the parameter; an unknown parameter is warned about.\n"
            "While it runs (dynamic_reconfigure: rosrun dynamic_reconfigure dynparam set /sim pace 100):\n"
            "~pace and ~publish_rate at once, ~episode_steps from the next episode on (refused, with a\n"
            "warning saying why, while Actions drive the sim: a learner's run keeps its episode length).")
      .text();
}

}  // namespace quadruped_sim
