#include <gtest/gtest.h>

#include <stdexcept>

#include "quadruped_symmetry/side_names.h"

using namespace quadruped_symmetry;

TEST(SideNames, TokensAreWholeWordsAtAnyPosition) {
  const SideTokens t;
  EXPECT_EQ(sideOf("yaw_front_left", t), Side::kLeft);
  EXPECT_EQ(sideOf("right_hip", t), Side::kRight);
  EXPECT_EQ(sideOf("hip_right_pitch", t), Side::kRight);
  EXPECT_EQ(sideOf("left", t), Side::kLeft);
  // Not separated: no token.
  EXPECT_EQ(sideOf("leftover_joint", t), Side::kNone);
  EXPECT_EQ(sideOf("upright", t), Side::kNone);
  EXPECT_EQ(sideOf("tail_pitch", t), Side::kNone);
}

TEST(SideNames, SwapKeepsCaseAndIsAnInvolution) {
  const SideTokens t;
  EXPECT_EQ(swapSide("toe_force_front_left", t), "toe_force_front_right");
  EXPECT_EQ(swapSide("Right_Hip", t), "Left_Hip");
  EXPECT_EQ(swapSide("HIP_LEFT", t), "HIP_RIGHT");
  EXPECT_EQ(swapSide("left_to_right", t), "right_to_left");
  EXPECT_EQ(swapSide("upright", t), "upright");
  for (const char* name : {"a_left_b", "RIGHT", "x__left__", "_right"}) {
    EXPECT_EQ(swapSide(swapSide(name, t), t), name) << name;
  }
}

TEST(SideNames, ConfigurableSpellingsAndSeparators) {
  SideTokens t;
  t.left = {"l", "left"};
  t.right = {"r", "right"};
  t.separators = "_-";
  EXPECT_EQ(swapSide("hip-l", t), "hip-r");
  EXPECT_EQ(swapSide("hip_left", t), "hip_r");  // the first spelling of the other side
  // Every spelling of a side pairs with every spelling of the other.
  const std::vector<int> c = pairBySide({"hip_l", "hip-right", "neck"}, t, "joint");
  EXPECT_EQ(c, (std::vector<int>{1, 0, 2}));
}

TEST(SideNames, PairsCounterpartsAndKeepsCentralNames) {
  const std::vector<std::string> names = {"yaw_front_left", "yaw_front_right", "tail", "yaw_back_right",
                                          "yaw_back_left"};
  const std::vector<int> c = pairBySide(names, SideTokens{}, "joint");
  EXPECT_EQ(c, (std::vector<int>{1, 0, 2, 4, 3}));
}

TEST(SideNames, RefusesUnpairedRepeatedAndDoubleClaims) {
  const SideTokens t;
  try {
    pairBySide({"pitch_left", "pitch_middle"}, t, "joint");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'pitch_left' has a side token but no counterpart 'pitch_right'"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(pairBySide({"a", "a"}, t, "joint"), std::invalid_argument);
  try {
    pairBySide({"pitch_left", "PITCH_LEFT", "pitch_right"}, t, "joint");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("claim"), std::string::npos) << e.what();
  }
}

TEST(SideNames, ValidateNamesTheBadToken) {
  SideTokens t;
  t.right = {"left"};
  EXPECT_THROW(t.validate(), std::invalid_argument);
  t.right = {"ri_ght"};
  EXPECT_THROW(t.validate(), std::invalid_argument);
  t.right = {""};
  EXPECT_THROW(t.validate(), std::invalid_argument);
  t.right = {};
  EXPECT_THROW(t.validate(), std::invalid_argument);
  t.right = {"right"};
  EXPECT_NO_THROW(t.validate());
}
