// The nodes' one way of reading ROS parameters (the sim node, the symmetry node and the learner
// alike), ros_controllers style: a private parameter with a default, its value logged, its type
// checked. ROS glue, apart from quadruped_common's ROS-free library.
#pragma once

#include <ros/ros.h>

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "quadruped_common/param_table.h"

namespace quadruped_common {

// Reads a private parameter that holds the default on entry and the value taken on return, and
// logs "<node>: param ~name = value" at DEBUG; logSummary() says in one INFO line how many were
// read and which were set (param_summary.h). A parameter set with the wrong type (a list for a number, a
// float for an integer, a negative seed) throws std::invalid_argument naming it and what it
// holds, instead of silently keeping the default. Floats accept integers ("1" for 1.0);
// a string list also accepts one comma-separated string ("sim0,sim1").
class ParamReader {
 public:
  ParamReader(const ros::NodeHandle& pnh, std::string node) : pnh_(pnh), node_(std::move(node)) {}

  void read(const std::string& name, int* value);
  void read(const std::string& name, double* value);
  void read(const std::string& name, float* value);
  void read(const std::string& name, bool* value);
  void read(const std::string& name, std::uint64_t* value);
  void read(const std::string& name, std::string* value);
  void read(const std::string& name, std::vector<int>* value);
  void read(const std::string& name, std::vector<std::string>* value);

  // A parameter table's visitor (param_table.h): forEachSimParam(config, reader) reads every
  // entry into its field, the field's value the default.
  template <typename Value>
  void operator()(const ParamInfo& info, Value& value) {
    read(info.name, &value);
  }

  // Names read so far.
  const std::set<std::string>& known() const { return known_; }
  // The private parameters that are set but that nothing read (typos such as ~bach_size).
  std::vector<std::string> unknown() const;
  // Warns "<node>: parameter ~x is set but is not a parameter of this node (a typo?); ignored"
  // for each of unknown().
  void warnUnknown() const;
  // One INFO line: the count of parameters read and the set ones with their values.
  void logSummary() const;

 private:
  // The parameter's value when set; false when unset.
  bool fetch(const std::string& name, XmlRpc::XmlRpcValue* value);
  [[noreturn]] void wrongType(const std::string& name, XmlRpc::XmlRpcValue& value, const char* expected) const;
  void log(const std::string& name, const std::string& text);

  ros::NodeHandle pnh_;
  std::string node_;
  std::set<std::string> known_;
  std::set<std::string> set_names_;                          // read and set on the server
  std::vector<std::pair<std::string, std::string>> set_;     // those, in reading order, with their values
};

}  // namespace quadruped_common
