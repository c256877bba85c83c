// --help for the nodes: a node that is asked for help prints its private parameters with their
// defaults and exits 0 before ros::init (so no master is needed, and none is contacted). The lines
// come from the node's parameter tables (param_table.h), the defaults from a default config.
// ROS-free, header-only.
#pragma once

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "quadruped_common/param_table.h"

namespace quadruped_common {

// True when an argument is --help or -h (ROS remappings such as _mode:=paced are not).
inline bool helpRequested(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) return true;
  }
  return false;
}

// The text: usage, what the node does, then one line per parameter: ~name (default): meaning.
// A table visits it: const SimNodeConfig defaults; forEachSimParam(defaults, help) adds every entry.
class NodeHelp {
 public:
  NodeHelp(std::string package, std::string node, std::string summary)
      : package_(std::move(package)), node_(std::move(node)), summary_(std::move(summary)) {}

  // One table entry, its default the visited config's value.
  template <typename Value>
  void operator()(const ParamInfo& info, const Value& default_value) {
    params_.push_back({info.name, paramText(default_value), info.help});
  }
  NodeHelp& note(const std::string& text) {
    notes_.push_back(text);
    return *this;
  }

  std::string text() const {
    std::ostringstream out;
    out << "usage: rosrun " << package_ << " " << node_ << " [_param:=value ...] [name:=remapped]\n\n"
        << summary_ << "\n\nprivate parameters (default):\n";
    for (const Param& p : params_) {
      out << "  ~" << p.name << " (" << p.default_value << "): " << p.meaning << "\n";
    }
    for (const std::string& n : notes_) out << "\n" << n << "\n";
    return out.str();
  }

 private:
  struct Param {
    std::string name;
    std::string default_value;
    std::string meaning;
  };
  std::string package_;
  std::string node_;
  std::string summary_;
  std::vector<Param> params_;
  std::vector<std::string> notes_;
};

}  // namespace quadruped_common
