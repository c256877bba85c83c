// rostest of two sims feeding one learner at once (learner_two_sims.test): the sims run their
// episodes concurrently, each as one of the agent's actors (sim 0 the agent's seeds, sim1 its own),
// neither refuses an answer (no action went to the wrong sim or step), and every step of either
// becomes one transition, none joining the two sims' steps.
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

// Which sim each step came from, in the order they arrived.
class Arrivals {
 public:
  Arrivals() {
    subs_.push_back(nh_.subscribe<quadruped_msgs::EnvStep>("/step", 5000, [this](const quadruped_msgs::EnvStep::ConstPtr&) { order_.push_back(0); }));
    subs_.push_back(nh_.subscribe<quadruped_msgs::EnvStep>("/sim1/step", 5000, [this](const quadruped_msgs::EnvStep::ConstPtr&) { order_.push_back(1); }));
  }
  // How often the next step came from the other sim.
  int switches() const {
    int n = 0;
    for (size_t i = 1; i < order_.size(); ++i) n += order_[i] != order_[i - 1];
    return n;
  }

 private:
  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  std::vector<int> order_;
};

}  // namespace

TEST(LearnerTwoSims, BothSimsFeedOneLearnerAtOnce) {
  ros::NodeHandle pnh("~");
  std::string dir;
  int seed = 0;
  pnh.getParam("dir", dir);
  pnh.getParam("seed", seed);
  SimWatch a(""), b("sim1");
  Arrivals arrivals;
  // Both sims heard before the learner starts (it waits for a statistics subscriber).
  ASSERT_TRUE(a.client.waitConnected(1, 30.0));
  ASSERT_TRUE(b.client.waitConnected(1, 30.0));
  StatisticsLog statistics;
  ASSERT_TRUE(waitForDone(dir, 90.0)) << "the learner wrote no done marker in " << dir;
  spinFor(0.5);

  // The run stops at the end of the episode that reaches 300 steps; the other sim's running
  // episode ends there too (interrupted, its steps kept). Every step of either: one transition.
  const auto done = readKeyValues(dir + "/done");
  const int steps = std::stoi(done.at("environment_steps"));
  EXPECT_GE(steps, 300);
  EXPECT_LT(steps, 300 + 2 * 50);
  EXPECT_EQ(done.at("replay_size"), done.at("environment_steps"));
  EXPECT_LE(std::stoi(done.at("interrupted_episodes")), 1);
  const int episodes = std::stoi(done.at("episodes"));
  EXPECT_GE(episodes, 6);

  // Sim 0 ran the agent's seed sequence, sim1 its own (seed + 1): both ran several episodes.
  std::set<uint64_t> agent_seeds, sim1_seeds;
  for (int n = 0; n < 2 * episodes; ++n) {
    agent_seeds.insert(quadruped_sim::episodeSeed(static_cast<uint64_t>(seed), n));
    sim1_seeds.insert(quadruped_sim::episodeSeed(static_cast<uint64_t>(seed) + 1, n));
  }
  int ran_a = 0, ran_b = 0;
  for (uint64_t s : a.seeds()) ran_a += agent_seeds.count(s);
  for (uint64_t s : b.seeds()) ran_b += sim1_seeds.count(s);
  EXPECT_GE(ran_a, 2);
  EXPECT_GE(ran_b, 2);
  std::cout << "sim (root) ran " << ran_a << " episodes, sim1 ran " << ran_b << "; the next step came from the other sim "
            << arrivals.switches() << " times\n";
  // At once, not in turn: the sims' steps interleave far more often than episodes change hands.
  EXPECT_GT(arrivals.switches(), 4 * episodes);

  // No answer reached the wrong sim or the wrong step: neither sim refused one.
  SimClient* clients[] = {&a.client, &b.client};
  for (SimClient* c : clients) {
    ASSERT_TRUE(c->waitForRefused(0, 5.0));
    EXPECT_EQ(c->refused().count, 0u) << c->refused().last_reason;
  }
  // Steps of each sim up to its last one: consecutive indices within each episode.
  for (SimClient* c : clients) {
    const auto& steps_seen = c->steps();
    for (size_t i = 1; i < steps_seen.size(); ++i) {
      if (steps_seen[i]->episode_id == steps_seen[i - 1]->episode_id && !steps_seen[i]->first) {
        EXPECT_EQ(steps_seen[i]->step_index, steps_seen[i - 1]->step_index + 1);
      }
    }
  }
  // One curve row per finished episode of either sim.
  EXPECT_EQ(readCsv(dir + "/learning_curve.csv").rows.size(), static_cast<size_t>(episodes));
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
