#include "quadruped_common/param_reader.h"

#include "quadruped_common/param_summary.h"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace quadruped_common {

namespace {

const char* typeName(XmlRpc::XmlRpcValue::Type type) {
  switch (type) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return "a bool";
    case XmlRpc::XmlRpcValue::TypeInt: return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble: return "a float";
    case XmlRpc::XmlRpcValue::TypeString: return "a string";
    case XmlRpc::XmlRpcValue::TypeArray: return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct: return "a dictionary";
    default: return "another type";
  }
}

// A number as an integer or a float parameter holds it (floats accept integers), or as a string
// that is wholly a number: roslaunch types value="3e-4" as a string (no '.' in it).
bool asDouble(XmlRpc::XmlRpcValue& value, double* out) {
  if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    *out = static_cast<double>(value);
    return true;
  }
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *out = static_cast<int>(value);
    return true;
  }
  if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
    const std::string text = static_cast<std::string>(value);
    char* end = nullptr;
    const double number = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size()) {
      *out = number;
      return true;
    }
  }
  return false;
}

// Shortest text that reads back as the same value (logs must show what the learner uses).
template <typename T>
std::string exact(T value) {
  std::ostringstream out;
  out << std::setprecision(std::numeric_limits<T>::max_digits10) << value;
  return out.str();
}

template <typename T>
std::string listText(const std::vector<T>& values) {
  std::ostringstream out;
  out << '[';
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  out << ']';
  return out.str();
}

}  // namespace

bool ParamReader::fetch(const std::string& name, XmlRpc::XmlRpcValue* value) {
  known_.insert(name);
  const bool set = pnh_.getParam(name, *value);
  if (set) set_names_.insert(name);
  return set;
}

void ParamReader::wrongType(const std::string& name, XmlRpc::XmlRpcValue& value, const char* expected) const {
  std::string text;
  try {
    text = value.toXml();
  } catch (const std::exception&) {
    text = "?";
  }
  throw std::invalid_argument("parameter " + pnh_.resolveName(name) + " holds " + typeName(value.getType()) + " (" +
                              text + "), expected " + expected);
}

void ParamReader::log(const std::string& name, const std::string& text) {
  ROS_DEBUG("%s: param ~%s = %s", node_.c_str(), name.c_str(), text.c_str());
  if (set_names_.count(name)) {
    for (const auto& entry : set_) {
      if (entry.first == name) return;
    }
    set_.emplace_back(name, text);
  }
}

void ParamReader::logSummary() const {
  ROS_INFO("%s", parameterSummary(node_, known_.size(), set_).c_str());
}

void ParamReader::read(const std::string& name, int* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt) wrongType(name, v, "an integer");
    *value = static_cast<int>(v);
  }
  log(name, std::to_string(*value));
}

void ParamReader::read(const std::string& name, double* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v) && !asDouble(v, value)) wrongType(name, v, "a number");
  log(name, exact(*value));
}

void ParamReader::read(const std::string& name, float* value) {
  XmlRpc::XmlRpcValue v;
  double number = 0;
  if (fetch(name, &v)) {
    if (!asDouble(v, &number)) wrongType(name, v, "a number");
    *value = static_cast<float>(number);
  }
  log(name, exact(*value));
}

void ParamReader::read(const std::string& name, bool* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) wrongType(name, v, "true or false");
    *value = static_cast<bool>(v);
  }
  log(name, *value ? "true" : "false");
}

void ParamReader::read(const std::string& name, std::uint64_t* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    // XmlRpc integers are 32-bit: larger seeds come as strings of digits.
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt && static_cast<int>(v) >= 0) {
      *value = static_cast<std::uint64_t>(static_cast<int>(v));
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString &&
               static_cast<std::string>(v).find_first_not_of("0123456789") == std::string::npos &&
               !static_cast<std::string>(v).empty()) {
      *value = std::stoull(static_cast<std::string>(v));
    } else {
      wrongType(name, v, "a non-negative integer");
    }
  }
  log(name, std::to_string(*value));
}

void ParamReader::read(const std::string& name, std::string* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString) wrongType(name, v, "a string");
    *value = static_cast<std::string>(v);
  }
  log(name, "'" + *value + "'");
}

void ParamReader::read(const std::string& name, std::vector<int>* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    std::vector<int> list;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      list.push_back(static_cast<int>(v));  // one layer: "64" arrives as an integer
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
      for (int i = 0; i < v.size(); ++i) {
        if (v[i].getType() != XmlRpc::XmlRpcValue::TypeInt) wrongType(name, v, "a list of integers");
        list.push_back(static_cast<int>(v[i]));
      }
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
      // "64,64" from a launch argument.
      std::stringstream parts(static_cast<std::string>(v));
      for (std::string part; std::getline(parts, part, ',');) {
        std::size_t used = 0;
        int entry = 0;
        try {
          entry = std::stoi(part, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || part.find_first_not_of(" ", used) != std::string::npos) wrongType(name, v, "a list of integers");
        list.push_back(entry);
      }
    } else {
      wrongType(name, v, "a list of integers");
    }
    *value = list;
  }
  log(name, listText(*value));
}

void ParamReader::read(const std::string& name, std::vector<std::string>* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    std::vector<std::string> list;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
      for (int i = 0; i < v.size(); ++i) {
        if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString) wrongType(name, v, "a list of strings");
        list.push_back(static_cast<std::string>(v[i]));
      }
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
      // "sim0,sim1" from a launch argument; "" is one entry: the node's own namespace.
      std::stringstream parts(static_cast<std::string>(v));
      std::string part;
      while (std::getline(parts, part, ',')) list.push_back(part);
      if (list.empty()) list.push_back("");
    } else {
      wrongType(name, v, "a list of strings");
    }
    *value = list;
  }
  std::vector<std::string> quoted;
  for (const std::string& entry : *value) quoted.push_back("'" + entry + "'");
  log(name, listText(quoted));
}

std::vector<std::string> ParamReader::unknown() const {
  std::vector<std::string> names, result;
  if (!ros::param::getParamNames(names)) return result;
  const std::string prefix = pnh_.getNamespace() + "/";
  for (const std::string& full : names) {
    if (full.rfind(prefix, 0) != 0) continue;
    // The first path element below the node's namespace (a dictionary parameter's members belong to it).
    const std::string rest = full.substr(prefix.size());
    const std::string name = rest.substr(0, rest.find('/'));
    if (!known_.count(name) && (result.empty() || result.back() != name)) result.push_back(name);
  }
  return result;
}

void ParamReader::warnUnknown() const {
  for (const std::string& name : unknown()) {
    ROS_WARN("%s: parameter %s is set but is not a parameter of this node (a typo?); ignored", node_.c_str(),
             pnh_.resolveName(name).c_str());
  }
}

}  // namespace quadruped_common
