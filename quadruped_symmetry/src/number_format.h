// Numbers in error messages: 12 significant digits, no "-0".
#pragma once

#include <Eigen/Core>
#include <sstream>
#include <string>

namespace quadruped_symmetry {

inline std::string formatNumber(double x) {
  std::ostringstream s;
  s.precision(12);
  s << (x == 0.0 ? 0.0 : x);
  return s.str();
}

inline std::string formatVector(const Eigen::Vector3d& v) {
  return "(" + formatNumber(v.x()) + ", " + formatNumber(v.y()) + ", " + formatNumber(v.z()) + ")";
}

inline std::string formatRange(double lo, double hi) { return "[" + formatNumber(lo) + ", " + formatNumber(hi) + "]"; }

}  // namespace quadruped_symmetry
