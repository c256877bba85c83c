// What the replay and n-step adder tests share.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace quadruped_mpo {

// Runs f, expects std::invalid_argument whose message contains needle.
template <typename F>
void expectInvalidArgument(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what();
  }
}

}  // namespace quadruped_mpo
