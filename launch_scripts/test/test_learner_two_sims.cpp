// rostest of two sims feeding one learner (learner_two_sims.test): both sims run episodes the
// learner seeded, neither refuses an answer (no action went to the wrong sim or step), and the
// episodes reach the agent whole, one at a time: the learning curve is the in-process one.
#include <gtest/gtest.h>

#include <set>

#include "learner_test_helpers.h"
#include "quadruped_sim/seed_sequence.h"

using namespace quadruped_launch_test;

namespace {

// One sim's published first steps (seeds) and its refusal count.
struct SimWatch {
  explicit SimWatch(const std::string& ns) : client(ns) {}
  std::set<uint64_t> seeds() const {
    std::set<uint64_t> seeds;
    for (const auto& step : client.steps()) {
      if (step->first) seeds.insert(step->seed);
    }
    return seeds;
  }
  SimClient client;  // listens only: the learner answers
};

}  // namespace

TEST(LearnerTwoSims, BothSimsFeedOneLearnerEpisodeByEpisode) {
  ros::NodeHandle pnh("~");
  std::string dir;
  int seed = 0;
  pnh.getParam("dir", dir);
  pnh.getParam("seed", seed);
  SimWatch a(""), b("sim1");
  // Both sims heard before the learner starts (it waits for a statistics subscriber).
  ASSERT_TRUE(a.client.waitConnected(1, 30.0));
  ASSERT_TRUE(b.client.waitConnected(1, 30.0));
  StatisticsLog statistics;
  ASSERT_TRUE(waitForDone(dir, 90.0)) << "the learner wrote no done marker in " << dir;
  spinFor(0.5);

  const auto done = readKeyValues(dir + "/done");
  EXPECT_EQ(done.at("environment_steps"), "300");
  EXPECT_EQ(done.at("replay_size"), "300");  // one transition per step of either sim
  EXPECT_EQ(done.at("interrupted_episodes"), "0");
  const int episodes = std::stoi(done.at("episodes"));
  EXPECT_EQ(episodes, 6);

  // Every episode seed of the learner's sequence went to one of the two sims, and both ran some.
  std::set<uint64_t> expected;
  for (int n = 0; n < episodes; ++n) expected.insert(quadruped_sim::episodeSeed(static_cast<uint64_t>(seed), n));
  std::set<uint64_t> ran_a, ran_b;
  for (uint64_t s : a.seeds()) if (expected.count(s)) ran_a.insert(s);
  for (uint64_t s : b.seeds()) if (expected.count(s)) ran_b.insert(s);
  EXPECT_GE(ran_a.size(), 2u);
  EXPECT_GE(ran_b.size(), 2u);
  std::set<uint64_t> both = ran_a;
  both.insert(ran_b.begin(), ran_b.end());
  EXPECT_EQ(both, expected);
  std::cout << "sim (root) ran " << ran_a.size() << " episodes, sim1 ran " << ran_b.size() << "\n";

  // No answer reached the wrong sim or the wrong step: neither sim refused one.
  SimClient* clients[] = {&a.client, &b.client};
  for (SimClient* c : clients) {
    ASSERT_TRUE(c->waitForRefused(0, 5.0));
    EXPECT_EQ(c->refused().count, 0u) << c->refused().last_reason;
  }
  // Steps of each sim up to its last one: consecutive indices within each episode.
  for (SimClient* c : clients) {
    const auto& steps = c->steps();
    for (size_t i = 1; i < steps.size(); ++i) {
      if (steps[i]->episode_id == steps[i - 1]->episode_id && !steps[i]->first) {
        EXPECT_EQ(steps[i]->step_index, steps[i - 1]->step_index + 1);
      }
    }
  }

  // The same curve as one in-process environment: no step of one sim ever joined the other's.
  quadruped_mpo::ExperimentConfig config = inProcessConfig(pnh, dir + "/inprocess", 300);
  quadruped_mpo::runExperiment(config, std::cout);
  const Csv ros_curve = readCsv(dir + "/learning_curve.csv");
  const Csv in_process = readCsv(dir + "/inprocess/learning_curve.csv");
  EXPECT_EQ(ros_curve.rows.size(), in_process.rows.size());
  std::string why;
  EXPECT_EQ(curveDifferences(ros_curve, in_process, &why), 0) << why;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_learner_two_sims");
  ros::NodeHandle nh;
  const int result = RUN_ALL_TESTS();
  // A passing run leaves nothing in /tmp; a failing one keeps its files to look at.
  if (result == 0) removeRunDirectory();
  return result;
}
