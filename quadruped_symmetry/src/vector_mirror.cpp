#include "quadruped_symmetry/vector_mirror.h"

#include "number_format.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace quadruped_symmetry {
namespace {

using Drive = std::map<std::string, double>;

std::string format(const Drive& drive) {
  std::string s = "{";
  for (const auto& [joint, c] : drive) s += (s.size() > 1 ? ", " : "") + joint + ": " + formatNumber(c);
  return s + "}";
}

// The actuator's joints as a map, each joint a movable joint of the URDF and listed once.
Drive driveOf(const ActuatorDrive& a, const JointMirror& joints) {
  Drive drive;
  for (const auto& [joint, coefficient] : a.joints) {
    if (joints.index(joint) < 0) {
      throw std::invalid_argument("actuator '" + a.name + "' drives '" + joint + "', which is not a movable joint of the URDF");
    }
    if (!std::isfinite(coefficient)) {
      throw std::invalid_argument("actuator '" + a.name + "' has coefficient " + formatNumber(coefficient) + " on '" + joint + "'");
    }
    if (!drive.emplace(joint, coefficient).second) {
      throw std::invalid_argument("actuator '" + a.name + "' lists joint '" + joint + "' twice");
    }
  }
  if (drive.empty()) throw std::invalid_argument("actuator '" + a.name + "' drives no joint");
  return drive;
}

// The drive the mirrored actuator must have: each joint replaced by its counterpart, each
// coefficient times the joint's sign.
Drive mirrored(const Drive& drive, const JointMirror& joints) {
  Drive out;
  for (const auto& [joint, coefficient] : drive) {
    const int j = joints.index(joint);
    out[joints.names[joints.counterpart[j]]] = joints.sign[j] * coefficient;
  }
  return out;
}

// The common factor s with candidate = s * target, or 0 when there is none.
int commonSign(const Drive& target, const Drive& candidate, double tolerance) {
  for (const int s : {1, -1}) {
    bool all = true;
    for (const auto& [joint, c] : target) all = all && std::abs(candidate.at(joint) - s * c) <= tolerance;
    if (all) return s;
  }
  return 0;
}

bool sameJoints(const Drive& a, const Drive& b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](const auto& x, const auto& y) { return x.first == y.first; });
}

}  // namespace

const char* toString(EntryRule rule) {
  switch (rule) {
    case EntryRule::kJointAngle: return "angle";
    case EntryRule::kJointVelocity: return "velocity";
    case EntryRule::kActuatorActivation: return "activation";
    case EntryRule::kPolarComponent: return "polar";
    case EntryRule::kAxialComponent: return "axial";
    case EntryRule::kInvariant: return "scalar";
  }
  return "unknown";
}

SignedPermutation mirrorActuators(const std::vector<ActuatorDrive>& actuators, const JointMirror& joints,
                                  const SideTokens& tokens, double tolerance) {
  std::vector<Drive> drives;
  std::vector<std::string> names;
  for (const ActuatorDrive& a : actuators) {
    drives.push_back(driveOf(a, joints));
    names.push_back(a.name);
  }
  const std::vector<int> by_name = pairBySide(names, tokens, "actuator");

  std::vector<int> perm(actuators.size());
  std::vector<int> sign(actuators.size());
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    const ActuatorDrive& a = actuators[i];
    const Drive target = mirrored(drives[i], joints);
    // The one actuator that drives the mirrored joints with mirrored coefficients.
    int found = -1;
    int found_sign = 0;
    std::string mismatch;
    for (std::size_t k = 0; k < actuators.size(); ++k) {
      if (!sameJoints(target, drives[k])) continue;
      const int s = commonSign(target, drives[k], tolerance);
      if (s == 0) {
        mismatch += " '" + actuators[k].name + "' drives those joints with " + format(drives[k]) + ";";
        continue;
      }
      if (found >= 0) {
        throw std::invalid_argument("actuators '" + actuators[found].name + "' and '" + actuators[k].name +
                                    "' both drive the mirror image " + format(target) + " of actuator '" + a.name + "'");
      }
      found = static_cast<int>(k);
      found_sign = s;
    }
    if (found < 0) {
      throw std::invalid_argument("actuator '" + a.name + "' drives " + format(drives[i]) + ", whose mirror image is " +
                                  format(target) + " (up to one common sign), and no actuator drives that:" +
                                  (mismatch.empty() ? std::string(" none drives those joints") : mismatch));
    }
    // Its name must tell the same story as its joints.
    if (by_name[i] != found) {
      throw std::invalid_argument("actuator '" + a.name + "' mirrors by its joints onto '" + actuators[found].name +
                                  "' but by its name onto '" + actuators[by_name[i]].name + "'");
    }
    // Clipping commutes with the mirror only if the control ranges mirror.
    const ActuatorDrive& b = actuators[found];
    const double lo = found_sign > 0 ? a.ctrl_min : -a.ctrl_max;
    const double hi = found_sign > 0 ? a.ctrl_max : -a.ctrl_min;
    if (std::abs(lo - b.ctrl_min) > tolerance || std::abs(hi - b.ctrl_max) > tolerance) {
      throw std::invalid_argument("actuators '" + a.name + "' and '" + b.name + "' have asymmetric control ranges: " +
                                  formatRange(a.ctrl_min, a.ctrl_max) + " mirrors (sign " + std::to_string(found_sign) +
                                  ") to " + formatRange(lo, hi) + " but '" + b.name + "' has " +
                                  formatRange(b.ctrl_min, b.ctrl_max));
    }
    perm[i] = found;
    sign[i] = found_sign;
  }
  SignedPermutation map(std::move(perm), std::move(sign));
  if (!map.isInvolution()) throw std::logic_error("the derived action mirror is not an involution");
  return map;
}

SignedPermutation mirrorEntries(const std::vector<MirrorEntry>& entries, const JointMirror& joints,
                                const std::vector<ActuatorDrive>& actuators, const SignedPermutation& action_mirror,
                                const SideTokens& tokens) {
  if (action_mirror.size() != static_cast<int>(actuators.size())) {
    throw std::invalid_argument("action mirror of size " + std::to_string(action_mirror.size()) + " for " +
                                std::to_string(actuators.size()) + " actuators");
  }
  // Each entry is one (rule, source, component); components of vectors are 0..2.
  using Key = std::tuple<EntryRule, std::string, int>;
  std::map<Key, int> by_key;
  std::set<std::string> sensor_set;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const MirrorEntry& e = entries[i];
    const bool vector = e.rule == EntryRule::kPolarComponent || e.rule == EntryRule::kAxialComponent;
    if (vector ? (e.component < 0 || e.component > 2) : e.component != 0) {
      throw std::invalid_argument("observation entry " + std::to_string(i) + " '" + e.name + "': component " +
                                  std::to_string(e.component) + (vector ? " is outside 0..2" : " must be 0 for a " +
                                  std::string(toString(e.rule)) + " entry"));
    }
    const auto [it, inserted] = by_key.emplace(Key{e.rule, e.source, e.component}, static_cast<int>(i));
    if (!inserted) {
      throw std::invalid_argument("observation entries " + std::to_string(it->second) + " '" + entries[it->second].name +
                                  "' and " + std::to_string(i) + " '" + e.name + "' are the same " + toString(e.rule) +
                                  " of '" + e.source + "'");
    }
    if (vector || e.rule == EntryRule::kInvariant) sensor_set.insert(e.source);
  }
  // A vector is mirrored as a whole: all three components must be there.
  for (const auto& [key, i] : by_key) {
    const EntryRule rule = std::get<0>(key);
    if (rule != EntryRule::kPolarComponent && rule != EntryRule::kAxialComponent) continue;
    for (int c = 0; c < 3; ++c) {
      if (by_key.count(Key{rule, std::get<1>(key), c}) == 0) {
        throw std::invalid_argument("observation entry " + std::to_string(i) + " '" + entries[i].name + "': the " +
                                    toString(rule) + " vector '" + std::get<1>(key) + "' has no component " +
                                    std::to_string(c) + ", so it cannot be mirrored");
      }
    }
  }
  // Sensors pair by their names' side tokens.
  const std::vector<std::string> sensors(sensor_set.begin(), sensor_set.end());
  const std::vector<int> sensor_counterpart = pairBySide(sensors, tokens, "sensor");
  std::map<std::string, std::string> sensor_mirror;
  for (std::size_t i = 0; i < sensors.size(); ++i) sensor_mirror[sensors[i]] = sensors[sensor_counterpart[i]];
  std::map<std::string, int> actuator_index;
  for (std::size_t i = 0; i < actuators.size(); ++i) actuator_index[actuators[i].name] = static_cast<int>(i);

  std::vector<int> perm(entries.size());
  std::vector<int> sign(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const MirrorEntry& e = entries[i];
    const std::string where = "observation entry " + std::to_string(i) + " '" + e.name + "'";
    // The counterpart's source and the sign, by rule.
    std::string source;
    int s = 1;
    switch (e.rule) {
      case EntryRule::kJointAngle:
      case EntryRule::kJointVelocity: {
        const int j = joints.index(e.source);
        if (j < 0) throw std::invalid_argument(where + ": '" + e.source + "' is not a movable joint of the URDF");
        source = joints.names[joints.counterpart[j]];
        s = joints.sign[j];
        break;
      }
      case EntryRule::kActuatorActivation: {
        const auto it = actuator_index.find(e.source);
        if (it == actuator_index.end()) throw std::invalid_argument(where + ": '" + e.source + "' is not an actuator");
        source = actuators[action_mirror.perm()[it->second]].name;
        s = action_mirror.sign()[it->second];
        break;
      }
      case EntryRule::kPolarComponent:
        source = sensor_mirror.at(e.source);
        s = e.component == 1 ? -1 : 1;
        break;
      case EntryRule::kAxialComponent:
        source = sensor_mirror.at(e.source);
        s = e.component == 1 ? 1 : -1;
        break;
      case EntryRule::kInvariant:
        source = sensor_mirror.at(e.source);
        break;
    }
    const auto it = by_key.find(Key{e.rule, source, e.component});
    if (it == by_key.end()) {
      throw std::invalid_argument(where + ": its counterpart '" + source + "' has no " + toString(e.rule) +
                                  " entry (component " + std::to_string(e.component) + ")");
    }
    perm[i] = it->second;
    sign[i] = s;
  }
  SignedPermutation map(std::move(perm), std::move(sign));
  if (!map.isInvolution()) throw std::logic_error("the derived observation mirror is not an involution");
  return map;
}

}  // namespace quadruped_symmetry
