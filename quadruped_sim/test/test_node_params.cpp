// The sim package's node parameter tables: each node's --help lists every entry of its table
// with the config's default, the names are distinct, and the defaults pass the checks.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "lockstep_driver_params.h"
#include "quadruped_common/param_table.h"
#include "sim_node_params.h"

namespace {

using quadruped_common::ParamNames;
using quadruped_common::ParamsMissingFrom;

// The names of a table over config, each once.
template <typename Table, typename Config>
std::set<std::string> distinctNames(Table table, const Config& config) {
  ParamNames names;
  table(config, names);
  const std::set<std::string> distinct(names.names.begin(), names.names.end());
  EXPECT_EQ(distinct.size(), names.names.size()) << "a name is in the table twice";
  return distinct;
}

TEST(NodeParams, SimNodeHelpListsEveryTableEntry) {
  const std::string help = quadruped_sim::simNodeHelp();
  const quadruped_sim::SimNodeConfig defaults;
  ParamsMissingFrom check{help, {}};
  quadruped_sim::forEachSimParam(defaults, check);
  EXPECT_TRUE(check.missing.empty()) << check.missing.front() << " missing from\n" << help;
  EXPECT_EQ(distinctNames([](const auto& c, auto& v) { quadruped_sim::forEachSimParam(c, v); }, defaults).size(), 17u);
  EXPECT_NO_THROW(defaults.validate());
}

TEST(NodeParams, LockstepDriverHelpListsEveryTableEntry) {
  const std::string help = quadruped_sim::lockstepDriverHelp();
  const quadruped_sim::LockstepDriverConfig defaults;
  ParamsMissingFrom check{help, {}};
  quadruped_sim::forEachLockstepDriverParam(defaults, check);
  EXPECT_TRUE(check.missing.empty()) << check.missing.front() << " missing from\n" << help;
  EXPECT_EQ(distinctNames([](const auto& c, auto& v) { quadruped_sim::forEachLockstepDriverParam(c, v); }, defaults)
                .size(),
            7u);
  EXPECT_NO_THROW(defaults.validate());
}

TEST(NodeParams, ChecksNameTheParameter) {
  quadruped_sim::SimNodeConfig sim;
  sim.pace = 0;
  try {
    sim.validate();
    FAIL() << "pace 0 passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("parameter ~pace = 0 ", 0), 0u) << e.what();
  }
  quadruped_sim::LockstepDriverConfig driver;
  driver.action_low = 1;
  try {
    driver.validate();
    FAIL() << "an empty range passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "parameter ~action_low = 1, ~action_high = 1 is not a range");
  }
}

}  // namespace
