#include <gtest/gtest.h>

#include "quadruped_common/param_summary.h"

TEST(ParameterSummary, OneLineWithTheParametersThatWereSet) {
  const std::string line = quadruped_common::parameterSummary("sim_node", 17, {{"mode", "'paced'"}, {"pace", "100"}});
  EXPECT_EQ(line,
            "sim_node: 17 parameters, 2 set: ~mode = 'paced', ~pace = 100 (the others at their defaults: --help lists "
            "them, the DEBUG log each value)");
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_EQ(quadruped_common::parameterSummary("learner", 80, {}),
            "learner: 80 parameters, none set (all at their defaults: --help lists them, the DEBUG log each value)");
}
