// The learner's math checks the shapes its callers hand it: a mismatch is a programming error of
// the caller, reported by name.
#pragma once

#include <Eigen/Core>

#include <stdexcept>
#include <string>

namespace quadruped_mpo {

// std::invalid_argument "WHAT is RxC, expected R'xC'" unless rows x cols is want_rows x want_cols.
inline void requireShape(const std::string& what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                         Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols) {
    throw std::invalid_argument(what + " is " + std::to_string(rows) + "x" + std::to_string(cols) + ", expected " +
                                std::to_string(want_rows) + "x" + std::to_string(want_cols));
  }
}

}  // namespace quadruped_mpo
