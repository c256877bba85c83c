#include "quadruped_mpo/core/mpo_fields.h"

#include <cctype>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace quadruped_mpo {

namespace {

[[noreturn]] void notA(const std::string& what, const std::string& text, const char* kind) {
  throw std::invalid_argument(what + " takes " + kind + ", not '" + text + "'");
}

// The whole of text as a number of the given kind (strtoll / strtoull / strtod), or false.
template <typename T, typename Parse>
bool whole(const std::string& text, Parse parse, T* out) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  char* end = nullptr;
  errno = 0;
  const T value = parse(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size()) return false;
  *out = value;
  return true;
}

template <typename T>
std::string withPrecision(T value, int digits) {
  std::ostringstream out;
  out.precision(digits);
  out << value;
  return out.str();
}

}  // namespace

// describe()'s formats (the checkpoint fingerprints depend on them).
std::string flagOf(const FieldInfo& info) {
  std::string flag = std::string("--") + info.name;
  for (char& c : flag) {
    if (c == '_') c = '-';
  }
  return flag;
}

std::string fieldText(int value) { return std::to_string(value); }
std::string fieldText(float value) { return withPrecision(value, 9); }
std::string fieldText(double value) { return withPrecision(value, 17); }
std::string fieldText(bool value) { return value ? "1" : "0"; }
std::string fieldText(std::uint64_t value) { return std::to_string(value); }
std::string fieldText(const std::vector<int>& value) {
  std::string text;
  for (std::size_t i = 0; i < value.size(); ++i) text += (i ? "," : "") + std::to_string(value[i]);
  return text;
}

std::string fieldCheckFailure(FieldCheck check, double value) {
  switch (check) {
    case FieldCheck::kAny: return {};
    case FieldCheck::kPositive: return std::isfinite(value) && value > 0 ? "" : "must be finite and > 0";
    case FieldCheck::kNonNegative: return std::isfinite(value) && value >= 0 ? "" : "must be finite and >= 0";
    case FieldCheck::kFinite: return std::isfinite(value) ? "" : "must be finite";
    case FieldCheck::kUnitOpen: return value >= 0 && value < 1 ? "" : "must be in [0, 1)";
    case FieldCheck::kUnitClosed: return value >= 0 && value <= 1 ? "" : "must be in [0, 1]";
    case FieldCheck::kLayers: return "is not a list of layers";
  }
  return {};
}

std::string fieldCheckFailure(FieldCheck check, const std::vector<int>& value) {
  if (check != FieldCheck::kLayers) return {};
  if (value.empty()) return "needs at least one hidden layer";
  for (int size : value) {
    if (size <= 0) return "every layer size must be > 0";
  }
  return {};
}

void parseField(const std::string& what, const std::string& text, int* value) {
  long long parsed = 0;
  if (!whole(text, [](const char* s, char** e) { return std::strtoll(s, e, 10); }, &parsed)) notA(what, text, "an integer");
  if (parsed < std::numeric_limits<int>::min() || parsed > std::numeric_limits<int>::max()) {
    throw std::invalid_argument(what + " = " + text + " is out of range");
  }
  *value = static_cast<int>(parsed);
}

void parseField(const std::string& what, const std::string& text, double* value) {
  if (!whole(text, [](const char* s, char** e) { return std::strtod(s, e); }, value)) notA(what, text, "a number");
}

void parseField(const std::string& what, const std::string& text, float* value) {
  double parsed = 0;
  parseField(what, text, &parsed);
  *value = static_cast<float>(parsed);
}

void parseField(const std::string& what, const std::string& text, bool* value) {
  if (text == "1" || text == "true") {
    *value = true;
  } else if (text == "0" || text == "false") {
    *value = false;
  } else {
    notA(what, text, "0|1 (or false|true)");
  }
}

void parseField(const std::string& what, const std::string& text, ConditionSwitch<Condition>* value) {
  bool on = false;
  parseField(what, text, &on);
  if (on) {
    *value->condition = value->which;
  } else if (value->on()) {
    *value->condition = Condition::kNormal;
  }
}

void parseField(const std::string& what, const std::string& text, std::uint64_t* value) {
  unsigned long long parsed = 0;
  // strtoull takes "-1" as 2^64-1: a seed is written without a sign.
  if (text.empty() || text[0] == '-' ||
      !whole(text, [](const char* s, char** e) { return std::strtoull(s, e, 10); }, &parsed)) {
    notA(what, text, "an integer >= 0");
  }
  *value = parsed;
}

void parseField(const std::string& what, const std::string& text, std::vector<int>* value) {
  std::vector<int> layers;
  std::stringstream parts(text);
  for (std::string part; std::getline(parts, part, ',');) {
    int size = 0;
    parseField(what, part, &size);
    layers.push_back(size);
  }
  if (layers.empty()) throw std::invalid_argument(what + " needs at least one layer size");
  *value = layers;
}

}  // namespace quadruped_mpo
