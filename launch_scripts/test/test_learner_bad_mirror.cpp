// rostest: the learner refuses, with an error that names the field and both sizes, a mirror map
// that does not fit its layout, does not start on it, and starts once the right map arrives
// (learner_bad_mirror.test).
#include <gtest/gtest.h>
#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/MirrorMap.h>
#include <rosgraph_msgs/Log.h>

#include "learner_test_helpers.h"
#include "quadruped_symmetry/move_mirror.h"

using namespace quadruped_launch_test;

namespace {

quadruped_msgs::MirrorMap mapOf(const quadruped_symmetry::SagittalMirror& mirror) {
  quadruped_msgs::MirrorMap msg;
  msg.observation_names = mirror.observation_names;
  msg.observation_perm = mirror.observation.perm();
  msg.observation_sign.assign(mirror.observation.sign().begin(), mirror.observation.sign().end());
  msg.action_names = mirror.action_names;
  msg.action_perm = mirror.action.perm();
  msg.action_sign.assign(mirror.action.sign().begin(), mirror.action.sign().end());
  return msg;
}

}  // namespace

TEST(LearnerBadMirror, RefusesAMapOfTheWrongSizeAndStartsOnTheRightOne) {
  ros::NodeHandle nh;
  std::string dir;
  ros::NodeHandle("~").getParam("dir", dir);
  std::vector<rosgraph_msgs::Log> errors;
  ros::Subscriber log_sub = nh.subscribe<rosgraph_msgs::Log>("/rosout", 1000, [&](const rosgraph_msgs::Log::ConstPtr& m) {
    if (m->name == "/learner" && m->level >= rosgraph_msgs::Log::ERROR) errors.push_back(*m);
  });
  int actions = 0;
  ros::Subscriber action_sub =
      nh.subscribe<quadruped_msgs::Action>("/action", 100, [&](const quadruped_msgs::Action::ConstPtr&) { ++actions; });
  StatisticsLog statistics;
  ros::Publisher map_pub = nh.advertise<quadruped_msgs::MirrorMap>("/mirror_map", 1, /*latch=*/true);

  // A map one observation entry short (a layout of 77 values).
  const quadruped_msgs::MirrorMap good = mapOf(quadruped_symmetry::deriveMoveMirror());
  quadruped_msgs::MirrorMap bad = good;
  bad.observation_names.pop_back();
  bad.observation_perm.pop_back();
  bad.observation_sign.pop_back();
  ASSERT_TRUE(spinUntil([&] { return map_pub.getNumSubscribers() > 0; }, 30.0)) << "the learner does not subscribe to /mirror_map";
  // The learner refuses (and logs) every map it gets, but our /rosout subscription connects to it
  // in its own time: an error logged before then is lost. So the bad map goes out once a second
  // until its error comes back (CI once lost the only copy).
  for (int attempt = 0; attempt < 20 && errors.empty(); ++attempt) {
    map_pub.publish(bad);
    spinUntil([&] { return !errors.empty(); }, 1.0);
  }
  ASSERT_FALSE(errors.empty()) << "no error from the learner in 20 s of refused maps";
  const std::string& why = errors.front().msg;
  EXPECT_NE(why.find("/mirror_map"), std::string::npos) << why;
  EXPECT_NE(why.find("observation_perm has 77 entries"), std::string::npos) << why;
  EXPECT_NE(why.find("78"), std::string::npos) << why;
  std::cout << "the learner said: " << why << "\n";

  // It did not start on it: no action, no statistics.
  spinFor(1.5);
  EXPECT_EQ(actions, 0);
  EXPECT_TRUE(statistics.all().empty());

  // The right map: it starts, acts and learns, and finishes its 100 steps.
  map_pub.publish(good);
  EXPECT_TRUE(spinUntil([&] { return actions > 0; }, 30.0)) << "no action after the right map";
  ASSERT_TRUE(waitForDone(dir, 60.0));
  spinFor(0.3);
  ASSERT_FALSE(statistics.all().empty());
  EXPECT_EQ(statistics.all().back().condition, "augmented");
  EXPECT_EQ(readKeyValues(dir + "/done").at("environment_steps"), "100");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_learner_bad_mirror");
  ros::NodeHandle nh;
  const int result = RUN_ALL_TESTS();
  // A passing run leaves nothing in /tmp; a failing one keeps its files to look at.
  if (result == 0) removeRunDirectory();
  return result;
}
