// A node's private parameters declared once, as a table next to its config struct:
//   template <typename Config, typename Visitor>
//   void forEachSimParam(Config& c, Visitor&& visit) { visit(ParamInfo{"seed", "...", ParamCheck::kNonNegative}, c.seed); ... }
// The default is the field's initialiser. ParamReader reads every entry (param_reader.h),
// NodeHelp lists them with their defaults (node_help.h), ParamChecker applies each entry's check.
// ROS-free, header-only.
#pragma once

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadruped_common {

// What an entry's value must be on its own (checks across entries stay in the configs' validate()).
enum class ParamCheck {
  kAny,          // any value of its type
  kPositive,     // finite and > 0
  kNonNegative,  // finite and >= 0
  kFinite,       // finite
  kNotEmpty,     // a non-empty string or list
};

// One table entry: the private parameter ~name, what it means (one or more lines; the default is
// printed from the config, not written here), and its own check.
struct ParamInfo {
  const char* name;
  const char* help;
  ParamCheck check = ParamCheck::kAny;
};

// A value as --help and the error messages write it: numbers as an ostream does (6 significant
// digits), bools true/false, strings as they are ('' when empty), lists [a, b].
inline std::string paramText(int value) { return std::to_string(value); }
inline std::string paramText(std::uint64_t value) { return std::to_string(value); }
inline std::string paramText(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}
inline std::string paramText(float value) { return paramText(static_cast<double>(value)); }
inline std::string paramText(bool value) { return value ? "true" : "false"; }
inline std::string paramText(const std::string& value) { return value.empty() ? "''" : value; }
template <typename T>
std::string paramText(const std::vector<T>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + paramText(values[i]);
  return text + "]";
}

// Why value fails check ("is negative"); empty when it passes.
inline std::string paramCheckFailure(ParamCheck check, double value) {
  switch (check) {
    case ParamCheck::kPositive: return std::isfinite(value) && value > 0 ? "" : "must be finite and > 0";
    case ParamCheck::kNonNegative: return std::isfinite(value) && value >= 0 ? "" : "must be finite and >= 0";
    case ParamCheck::kFinite: return std::isfinite(value) ? "" : "is not finite";
    default: return "";
  }
}
inline std::string paramCheckFailure(ParamCheck check, int value) {
  if (check == ParamCheck::kPositive) return value > 0 ? "" : "must be > 0";
  if (check == ParamCheck::kNonNegative) return value >= 0 ? "" : "is negative";
  return "";
}
inline std::string paramCheckFailure(ParamCheck check, float value) {
  return paramCheckFailure(check, static_cast<double>(value));
}
inline std::string paramCheckFailure(ParamCheck, bool) { return ""; }
inline std::string paramCheckFailure(ParamCheck, std::uint64_t) { return ""; }
inline std::string paramCheckFailure(ParamCheck check, const std::string& value) {
  return check == ParamCheck::kNotEmpty && value.empty() ? "is empty" : "";
}
template <typename T>
std::string paramCheckFailure(ParamCheck check, const std::vector<T>& value) {
  return check == ParamCheck::kNotEmpty && value.empty() ? "is empty" : "";
}

// Throws std::invalid_argument "parameter ~name = value why" for the first entry of a table that
// fails its check. Used as a visitor: forEachSimParam(config, ParamChecker()).
struct ParamChecker {
  template <typename Value>
  void operator()(const ParamInfo& info, const Value& value) const {
    const std::string why = paramCheckFailure(info.check, value);
    if (!why.empty()) {
      throw std::invalid_argument("parameter ~" + std::string(info.name) + " = " + paramText(value) + " " + why);
    }
  }
};

// The names of a table's entries, in its order (tests).
struct ParamNames {
  std::vector<std::string> names;
  template <typename Value>
  void operator()(const ParamInfo& info, const Value&) {
    names.push_back(info.name);
  }
};

// The entries that a help text does not list as "  ~name (default): ", walking a default config
// (tests: a node's --help against its table).
struct ParamsMissingFrom {
  const std::string& help;
  std::vector<std::string> missing;
  template <typename Value>
  void operator()(const ParamInfo& info, const Value& value) {
    if (help.find("  ~" + std::string(info.name) + " (" + paramText(value) + "): ") == std::string::npos) {
      missing.push_back(info.name);
    }
  }
};

}  // namespace quadruped_common
