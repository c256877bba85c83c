// The one line a node logs at INFO about its parameters (each one's value goes to DEBUG): how many
// it read and the ones that were set, with their values. ROS-free, header-only.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace quadruped_common {

// "<node>: 17 parameters, 3 set: ~mode = 'paced', ~pace = 100, ~seed = 2 (the others at their
// defaults: --help lists them, the DEBUG log each value)"; "<node>: 17 parameters, none set (all at
// their defaults: ...)" without any.
inline std::string parameterSummary(const std::string& node, std::size_t read,
                                    const std::vector<std::pair<std::string, std::string>>& set) {
  std::string line = node + ": " + std::to_string(read) + " parameters, ";
  if (set.empty()) return line + "none set (all at their defaults: --help lists them, the DEBUG log each value)";
  line += std::to_string(set.size()) + " set: ";
  for (std::size_t i = 0; i < set.size(); ++i) line += (i ? ", ~" : "~") + set[i].first + " = " + set[i].second;
  return line + " (the others at their defaults: --help lists them, the DEBUG log each value)";
}

}  // namespace quadruped_common
