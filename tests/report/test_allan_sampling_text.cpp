// allan's sampling texts (apps/gyro-report/allan_sampling_text.h): the bin
// to suggest, when steps are fragmented, and which remedy a short record
// gets.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "allan_sampling_text.h"

namespace {

using gyro::SamplingStats;

TEST(AllanSamplingText, TheSuggestedBinIsTheFirst125StepAtLeastOneAndAHalfP99) {
  SamplingStats s;
  for (const auto& [p99, want] : {std::pair{0.004, 0.01},
                                  {0.0066, 0.01},
                                  {0.0067, 0.02},
                                  {0.012, 0.02},
                                  {0.03, 0.05},
                                  {0.07, 0.2},
                                  {0.6, 1.0}}) {
    s.p99_step_s = p99;
    EXPECT_NEAR(gyro::report::suggested_bin_s(s), want, 1e-12) << p99;
  }
  s.p99_step_s = std::nan("");
  EXPECT_TRUE(std::isnan(gyro::report::suggested_bin_s(s)));
}

TEST(AllanSamplingText, FragmentedNeedsManyOutsideStepsAndAShortLongestSegment) {
  SamplingStats s;
  s.timestamps = 1000;
  s.outside_share = 0.02;
  s.longest_segment_samples = 99;
  EXPECT_TRUE(gyro::report::fragmented(s));
  s.longest_segment_samples = 100;  // a tenth: the pauses, not the steps, decide
  EXPECT_FALSE(gyro::report::fragmented(s));
  s.longest_segment_samples = 99;
  s.outside_share = 0.01;  // a few lost slots
  EXPECT_FALSE(gyro::report::fragmented(s));
}

TEST(AllanSamplingText, AShortRecordIsToldToRecordLongerAndASplitOneToResample) {
  SamplingStats s;
  s.longest_segment_s = 12.5;
  s.longest_segment_samples = 2500;
  const std::string longer = gyro::report::short_data_help(s);
  EXPECT_NE(longer.find("remedy: record for longer"), std::string::npos) << longer;
  s.outside_window = 40;
  s.p99_step_s = 0.012;
  const std::string split = gyro::report::short_data_help(s);
  EXPECT_NE(split.find("--resample 0.02"), std::string::npos) << split;
  EXPECT_NE(split.find("reason: the time steps split the series"), std::string::npos) << split;
}

}  // namespace
