// test_calibration_stillness.cpp: the moving-calibration rule
// (gyro/calibration_stillness.h) on hand-made runs: the median of the
// others, the threshold, and each reason a run is left unjudged.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "gyro/calibration_stillness.h"

namespace {

using gyro::RunStillness;

TEST(CalibrationStillness, FlagsARunAtThreeTimesTheMedianOfTheOthers) {
  // N = 100: 0.07, 0.08, 0.06 and a moved 0.96; the moved run's reference is
  // the median of the other three (0.07), not of all four.
  const std::vector<RunStillness> runs = {
      {100, 1, "a", 0.07}, {100, 2, "b", 0.08}, {100, 3, "c", 0.96}, {100, 4, "d", 0.06}, {50, 1, "e", 0.2}};
  const auto review = gyro::review_stillness(runs);
  ASSERT_TRUE(review.any_stillness);
  const auto* moved = review.find(100, 3);
  ASSERT_NE(moved, nullptr);
  EXPECT_TRUE(moved->flagged);
  EXPECT_DOUBLE_EQ(*moved->others_median_dps, 0.07);
  EXPECT_DOUBLE_EQ(*moved->ratio, 0.96 / 0.07);
  // Run 2's others are 0.07, 0.96, 0.06: median 0.07, ratio 1.14.
  EXPECT_FALSE(review.find(100, 2)->flagged);
  EXPECT_DOUBLE_EQ(*review.find(100, 2)->others_median_dps, 0.07);
  ASSERT_EQ(review.flagged().size(), 1u);
  EXPECT_EQ(review.flagged()[0]->round, 3);
  // The lone run of N = 50 has nothing to compare with.
  EXPECT_EQ(review.find(50, 1)->unjudged, "no other run of this N has a stillness");
  EXPECT_EQ(review.find(7, 1), nullptr);
  EXPECT_NE(gyro::stillness_sentence(*moved).find("N = 100 round 3"), std::string::npos);
  EXPECT_NE(gyro::stillness_rule_text().find("3 x the median"), std::string::npos);
}

TEST(CalibrationStillness, LeavesRunsUnjudgedAndSaysWhy) {
  const std::vector<RunStillness> runs = {{5, 1, "a", 0.01},  {5, 2, "b", 0.9},  {20, 1, "c", std::nullopt},
                                          {20, 2, "d", -1.0}, {30, 1, "e", 0.5}, {30, 2, "f", 0.0}};
  const auto review = gyro::review_stillness(runs);
  EXPECT_TRUE(review.any_stillness);
  EXPECT_NE(review.find(5, 2)->unjudged.find("N < 10"), std::string::npos);
  EXPECT_FALSE(review.find(5, 2)->flagged);
  EXPECT_EQ(review.find(20, 1)->unjudged, "no stillness in the log");
  EXPECT_EQ(review.find(20, 2)->unjudged, "no stillness in the log");  // not a number >= 0
  EXPECT_EQ(review.find(30, 1)->unjudged, "the other runs' stillness is 0");
  EXPECT_TRUE(review.flagged().empty());
  EXPECT_FALSE(gyro::review_stillness({{20, 1, "c", std::nullopt}}).any_stillness);
}

}  // namespace
