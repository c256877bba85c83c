// symmetry_node's private parameters: the config with its defaults, the table that names each one
// once (read, --help, checks: quadruped_common/param_table.h), and the help text. ROS-free.
#pragma once

#include <string>

#include "quadruped_common/node_help.h"
#include "quadruped_common/param_table.h"

namespace quadruped_symmetry {

// Every private parameter of the node, with its default (forEachSymmetryParam says what each
// means).
struct SymmetryNodeConfig {
  std::string robot_description_param = "robot_description";
  std::string model_path;
  std::string world_frame = "odom";
  std::string base_frame = "base_link";
  std::string source_prefix;
  std::string mirrored_prefix = "mirrored/";
  double offset_y = 1.5;
  double twin_clearance = 0.1;
  double tf_rate = 50.0;
  bool publish_twin = true;

  // Throws std::invalid_argument naming the first bad parameter and its value.
  void validate() const;
};

// The table: each parameter's name, meaning and own check, in --help's order.
template <typename Config, typename Visitor>
void forEachSymmetryParam(Config& c, Visitor&& visit) {
  using quadruped_common::ParamCheck;
  using quadruped_common::ParamInfo;
  visit(ParamInfo{"robot_description_param", "parameter holding the URDF, in the node's namespace (waited for)",
                  ParamCheck::kNotEmpty},
        c.robot_description_param);
  visit(ParamInfo{"model_path", "MJCF for the observation layout ('': quadruped_sim's models/quadruped.xml)"},
        c.model_path);
  visit(ParamInfo{"world_frame", "fixed frame (the sim's ~world_frame)", ParamCheck::kNotEmpty}, c.world_frame);
  visit(ParamInfo{"base_frame", "the URDF's root link (the sim's ~base_frame)", ParamCheck::kNotEmpty}, c.base_frame);
  visit(ParamInfo{"source_prefix", "frame prefix of the original robot (the sim's ~frame_prefix)"}, c.source_prefix);
  visit(ParamInfo{"mirrored_prefix", "frame prefix of the mirrored twin (not empty: the robot's frames are not the twin's)",
                  ParamCheck::kNotEmpty},
        c.mirrored_prefix);
  visit(ParamInfo{"offset_y",
                  "m: the twin's torso stands this far beside the robot's along +y (the mirror plane goes\n"
                  "      through the robot's torso); further while the robot reaches toward the twin",
                  ParamCheck::kFinite},
        c.offset_y);
  visit(ParamInfo{"twin_clearance", "m: the least gap kept between the robot and the twin", ParamCheck::kNonNegative},
        c.twin_clearance);
  visit(ParamInfo{"tf_rate", "Hz: how often odom -> base_link is looked up and mirrored", ParamCheck::kPositive},
        c.tf_rate);
  visit(ParamInfo{"publish_twin", "publish the twin (mirrored joint states and tf); false: mirror_map only, no tf listener"},
        c.publish_twin);
}

inline void SymmetryNodeConfig::validate() const { forEachSymmetryParam(*this, quadruped_common::ParamChecker()); }

// --help: what the node does, then the table with the defaults.
inline std::string symmetryNodeHelp() {
  quadruped_common::NodeHelp help(
      "quadruped_symmetry", "symmetry_node",
      "The sagittal mirror on the ROS graph: derives it from the URDF in robot_description and the Move\n"
      "layout, publishes it latched on mirror_map (quadruped_msgs/MirrorMap) and, with ~publish_twin,\n"
      "mirrors joint_states onto mirrored/joint_states and odom -> base_link onto odom -> mirrored/base_link.");
  const SymmetryNodeConfig defaults;
  forEachSymmetryParam(defaults, help);
  return help.note("A bad value ends the node at start-up naming the parameter.").text();
}

}  // namespace quadruped_symmetry
