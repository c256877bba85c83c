// symmetry_node's parameter table: --help lists every entry with the config's default, and the
// defaults pass the checks while a bad value is named.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "quadruped_common/param_table.h"
#include "symmetry_node_params.h"

namespace {

TEST(SymmetryNodeParams, HelpListsEveryTableEntry) {
  const std::string help = quadruped_symmetry::symmetryNodeHelp();
  const quadruped_symmetry::SymmetryNodeConfig defaults;
  quadruped_common::ParamsMissingFrom check{help, {}};
  quadruped_symmetry::forEachSymmetryParam(defaults, check);
  EXPECT_TRUE(check.missing.empty()) << check.missing.front() << " missing from\n" << help;
  quadruped_common::ParamNames names;
  quadruped_symmetry::forEachSymmetryParam(defaults, names);
  EXPECT_EQ(names.names.size(), 10u);
}

TEST(SymmetryNodeParams, ChecksNameTheParameter) {
  EXPECT_NO_THROW(quadruped_symmetry::SymmetryNodeConfig().validate());
  quadruped_symmetry::SymmetryNodeConfig config;
  config.tf_rate = 0;
  try {
    config.validate();
    FAIL() << "tf_rate 0 passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "parameter ~tf_rate = 0 must be finite and > 0");
  }
}

}  // namespace
