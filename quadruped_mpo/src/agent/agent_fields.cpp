#include "quadruped_mpo/agent/agent_fields.h"

#include <cstdint>
#include <iomanip>
#include <sstream>
#include <type_traits>

namespace quadruped_mpo {

namespace {

// What a usage line shows for a field: a placeholder by its type, and its default readably
// (6 significant digits, not describe()'s exact 9).
const char* placeholder(int) { return "N"; }
const char* placeholder(std::uint64_t) { return "N"; }
const char* placeholder(float) { return "X"; }
const char* placeholder(double) { return "X"; }
const char* placeholder(bool) { return "0|1"; }
const char* placeholder(const ConditionSwitch<const Condition>&) { return "0|1"; }
const char* placeholder(const std::vector<int>&) { return "A,B,..."; }
template <typename T>
std::string readable(const T& value) {
  if constexpr (std::is_floating_point_v<T>) {
    std::ostringstream out;
    out << value;
    return out.str();
  } else {
    return fieldText(value);
  }
}

}  // namespace

std::string fieldParameterUsage(const AgentConfig& config) {
  std::ostringstream out;
  forEachAgentField(config, [&](const FieldInfo& info, const auto& field) {
    if (!info.option) return;
    out << "  ~" << std::left << std::setw(35) << info.name << ' ' << info.help << " (" << readable(field) << ")\n";
  });
  return out.str();
}

std::string fieldUsage(const AgentConfig& config) {
  std::ostringstream out;
  forEachAgentField(config, [&](const FieldInfo& info, const auto& field) {
    if (!info.option) return;
    const std::string option = flagOf(info) + " " + placeholder(field);
    out << "  " << std::left << std::setw(28) << option << ' ' << info.help << " (" << readable(field) << ")\n";
  });
  return out.str();
}

}  // namespace quadruped_mpo
