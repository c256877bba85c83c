// Two sim_nodes in their own namespaces under one master step independently: driving one
// leaves the other where it was, and each equals the library with its own seed.
#include <gtest/gtest.h>

#include "quadruped_sim/move_env.h"
#include "quadruped_sim/seed_sequence.h"
#include "sim_client.h"

using quadruped_launch_test::SimClient;
using quadruped_launch_test::differences;
using quadruped_launch_test::spinFor;

namespace {

// One namespaced sim and its in-process twin.
struct Twin {
  Twin(const std::string& ns, uint64_t action_seed) : sim(ns), actions(action_seed, quadruped_sim::MoveEnv::kActionSize) {}

  // Steps the sim and the library with the same action; false (with why) if they differ.
  bool step(std::string* why) {
    const std::vector<double> action = actions.next();
    if (!sim.stepWith(action)) {
      *why = "no answer";
      return false;
    }
    return differences(sim.latest(), env.step(action), why) == 0;
  }

  SimClient sim;
  quadruped_sim::MoveEnv env{quadruped_sim::MoveEnvConfig{}};
  quadruped_sim::SeededActions actions;
};

}  // namespace

TEST(SimTwoNamespaces, StepIndependently) {
  Twin a("a", 1), b("b", 2);
  ASSERT_TRUE(a.sim.waitConnected()) << "no step on " << ros::names::resolve("a/step");
  ASSERT_TRUE(b.sim.waitConnected()) << "no step on " << ros::names::resolve("b/step");
  // Different base seeds (1 and 2 in the .test file): different episodes.
  EXPECT_EQ(a.sim.latest().seed, quadruped_sim::episodeSeed(1, 0));
  EXPECT_EQ(b.sim.latest().seed, quadruped_sim::episodeSeed(2, 0));
  std::string why;
  EXPECT_EQ(differences(a.sim.latest(), a.env.reset(a.sim.latest().seed), &why), 0) << why;
  EXPECT_EQ(differences(b.sim.latest(), b.env.reset(b.sim.latest().seed), &why), 0) << why;

  // a alone: b does not move.
  for (int t = 0; t < 30; ++t) ASSERT_TRUE(a.step(&why)) << "a, step " << t << ": " << why;
  spinFor(0.2);
  EXPECT_EQ(a.sim.latest().step_index, 30u);
  EXPECT_EQ(b.sim.steps().size(), 1u);
  EXPECT_EQ(b.sim.latest().step_index, 0u);

  // Interleaved: each follows its own actions.
  for (int t = 0; t < 20; ++t) {
    ASSERT_TRUE(b.step(&why)) << "b, step " << t << ": " << why;
    ASSERT_TRUE(a.step(&why)) << "a, step " << t << ": " << why;
  }
  EXPECT_EQ(a.sim.latest().step_index, 50u);
  EXPECT_EQ(b.sim.latest().step_index, 20u);
  EXPECT_EQ(a.sim.refused().count + b.sim.refused().count, 0u);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_two_namespaces");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
