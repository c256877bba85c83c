// The Move reward at its boundaries: upright * move, with the control suite's linear tolerance.
#include <gtest/gtest.h>

#include <cmath>

#include "quadruped_sim/move_env.h"
#include "quadruped_sim/move_reward.h"

namespace quadruped_sim {
namespace {

TEST(MoveReward, UprightTermIsLinearFromUpsideDownToUpright) {
  EXPECT_DOUBLE_EQ(uprightReward(1.0), 1.0);
  EXPECT_DOUBLE_EQ(uprightReward(0.0), 0.5);
  EXPECT_DOUBLE_EQ(uprightReward(-1.0), 0.0);
}

TEST(MoveReward, StaysInZeroOneForUprightsAnUlpOutsideTheRangeAndForNaN) {
  // MuJoCo's torso z axis can be an ulp longer than 1 (the fuzzer's finding bf9f59d2).
  const double below = std::nextafter(-1.0, -2.0), above = std::nextafter(1.0, 2.0);
  EXPECT_EQ(uprightReward(below), 0.0);
  EXPECT_EQ(uprightReward(above), 1.0);
  EXPECT_EQ(uprightReward(std::nan("")), 0.0);
  EXPECT_EQ(forwardReward(std::nan(""), 0.5), 0.0);
  for (double u : {below, -1.0, 0.0, 1.0, above, std::nan("")}) {
    for (double v : {-1e300, -5.0, 0.0, 0.25, 7.0, std::nan("")}) {
      const double r = moveReward(u, v, 0.5);
      EXPECT_TRUE(r >= 0.0 && r <= 1.0) << "u " << u << " v " << v << " reward " << r;
    }
  }
}

TEST(MoveReward, ForwardTermAtItsBoundariesForBothTasks) {
  for (Task task : {Task::kWalk, Task::kRun}) {
    const double v = desiredSpeed(task);
    SCOPED_TRACE(toString(task));
    EXPECT_DOUBLE_EQ(forwardReward(-2.0 * v, v), 0.0);
    EXPECT_DOUBLE_EQ(forwardReward(-v, v), 0.0);
    EXPECT_DOUBLE_EQ(forwardReward(-0.5 * v, v), 0.25);
    EXPECT_DOUBLE_EQ(forwardReward(0.0, v), 0.5);
    EXPECT_DOUBLE_EQ(forwardReward(0.5 * v, v), 0.75);
    EXPECT_DOUBLE_EQ(forwardReward(v, v), 1.0);
    EXPECT_DOUBLE_EQ(forwardReward(2.0 * v, v), 1.0);
    // continuous at both ends of the ramp
    EXPECT_NEAR(forwardReward(v * (1.0 - 1e-9), v), 1.0, 1e-8);
    EXPECT_NEAR(forwardReward(-v * (1.0 - 1e-9), v), 0.0, 1e-8);
  }
}

TEST(MoveReward, ProductOfUprightAndMove) {
  const double v = desiredSpeed(Task::kWalk);
  // upright robot
  EXPECT_DOUBLE_EQ(moveReward(1.0, -v, v), 0.0);
  EXPECT_DOUBLE_EQ(moveReward(1.0, 0.0, v), 0.5);
  EXPECT_DOUBLE_EQ(moveReward(1.0, v, v), 1.0);
  EXPECT_DOUBLE_EQ(moveReward(1.0, 2.0 * v, v), 1.0);
  // upside down earns nothing however fast it moves
  EXPECT_DOUBLE_EQ(moveReward(-1.0, -v, v), 0.0);
  EXPECT_DOUBLE_EQ(moveReward(-1.0, 0.0, v), 0.0);
  EXPECT_DOUBLE_EQ(moveReward(-1.0, v, v), 0.0);
  EXPECT_DOUBLE_EQ(moveReward(-1.0, 2.0 * v, v), 0.0);
  // on its side, at speed
  EXPECT_DOUBLE_EQ(moveReward(0.0, 2.0 * v, v), 0.5);
  // run: walking speed is only part of the way
  EXPECT_DOUBLE_EQ(moveReward(1.0, 0.5, desiredSpeed(Task::kRun)), 0.55);
}

TEST(MoveTask, NamesAndSpeeds) {
  EXPECT_EQ(parseTask("walk"), Task::kWalk);
  EXPECT_EQ(parseTask("run"), Task::kRun);
  EXPECT_STREQ(toString(Task::kWalk), "walk");
  EXPECT_STREQ(toString(Task::kRun), "run");
  EXPECT_DOUBLE_EQ(desiredSpeed(Task::kWalk), 0.5);
  EXPECT_DOUBLE_EQ(desiredSpeed(Task::kRun), 5.0);
  try {
    parseTask("trot");
    FAIL() << "parseTask accepted 'trot'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trot"), std::string::npos) << e.what();
  }
}

TEST(MoveTask, ConfigValidationNamesTheField) {
  MoveEnvConfig config;
  EXPECT_NO_THROW(config.validate());
  config.episode_steps = 0;
  try {
    config.validate();
    FAIL() << "episode_steps 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("episode_steps"), std::string::npos) << e.what();
  }
  config = MoveEnvConfig();
  config.physics_steps_per_control = -3;
  try {
    config.validate();
    FAIL() << "physics_steps_per_control -3 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("physics_steps_per_control"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quadruped_sim
