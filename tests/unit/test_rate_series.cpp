// rate_series: tau0 from the median step or the files' stated interval, and
// gaps marked with a NaN where a step leaves the window (hand-made series).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "gyro/rate_series.h"

namespace {

using gyro::append_split_at_gaps;
using gyro::rate_tau0_s;
using gyro::split_pooled_at_gaps;

TEST(RateSeries, Tau0IsTheStatedIntervalOnlyWhenEveryFileStatesItAndTheStepsAgree) {
  const double median = 0.004999999999999;
  const std::vector<std::optional<double>> same{5000.0, 5000.0};
  EXPECT_EQ(rate_tau0_s(median, same), 0.005);
  const std::vector<std::optional<double>> one_silent{5000.0, std::nullopt};
  EXPECT_EQ(rate_tau0_s(median, one_silent), median);
  const std::vector<std::optional<double>> differ{5000.0, 1000.0};
  EXPECT_EQ(rate_tau0_s(median, differ), median);
  const std::vector<std::optional<double>> off{5000.0};
  EXPECT_EQ(rate_tau0_s(0.0051, off), 0.0051);  // 2 % away: the timestamps win
  EXPECT_EQ(rate_tau0_s(median, {}), median);
  EXPECT_TRUE(std::isnan(rate_tau0_s(std::nan(""), same)));
}

TEST(RateSeries, AStepOutsideTheWindowIsAGapBeforeItsSample) {
  const std::vector<double> t{0.0, 0.005, 0.010, 0.030, 0.035, 0.0351, std::nan(""), 0.045};
  const std::vector<double> r{1, 2, 3, 4, 5, 6, 7, 8};
  std::vector<double> out{-1.0};  // appended to, never cleared
  EXPECT_EQ(append_split_at_gaps(t, r, 0.005, 1.5, out), 4u);
  // 0.020 s step: gap before 4; 0.0001 s: gap before 6; NaN steps: gaps before 7 and 8.
  const std::vector<double> want{-1, 1, 2, 3, NAN, 4, 5, NAN, 6, NAN, 7, NAN, 8};
  ASSERT_EQ(out.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (std::isnan(want[i])) {
      EXPECT_TRUE(std::isnan(out[i])) << i;
    } else {
      EXPECT_EQ(out[i], want[i]) << i;
    }
  }
}

TEST(RateSeries, TheWindowEdgesAreInsideIt) {
  // Dyadic steps, so the edges tau0/G = 0.125 and tau0*G = 0.5 are exact.
  const std::vector<double> t{0.0, 0.5, 0.625, 0.6875};
  const std::vector<double> r{1, 2, 3, 4};
  std::vector<double> out;
  EXPECT_EQ(append_split_at_gaps(t, r, 0.25, 2.0, out), 1u);  // 0.0625 is below the window
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[2], 3.0);
  EXPECT_TRUE(std::isnan(out[3]));
}

TEST(RateSeries, SplittingPooledFilesInPlaceIsAppendingEachFileWithANaNBetween) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> pick(0, 99);
  std::vector<std::vector<double>> times(3), rates(3);
  for (std::size_t f = 0; f < 3; ++f) {
    double t = 100.0 * static_cast<double>(f);
    for (int k = 0; k < 1000; ++k) {
      const int c = pick(rng);  // a few steps too long, too short or backwards
      t += c == 0 ? 0.05 : c == 1 ? 0.0001 : c == 2 ? -0.01 : 0.005;
      times[f].push_back(t);
      rates[f].push_back(static_cast<double>(k) + 0.25 * static_cast<double>(f));
    }
  }
  times[1].resize(1);  // a file of one sample
  rates[1].resize(1);
  std::vector<double> want, pooled_t, pooled_rate;
  std::size_t want_gaps = 0;
  for (std::size_t f = 0; f < 3; ++f) {
    if (f > 0) {
      want.push_back(NAN);
      pooled_t.push_back(NAN);
      pooled_rate.push_back(NAN);
    }
    want_gaps += append_split_at_gaps(times[f], rates[f], 0.005, 1.5, want);
    pooled_t.insert(pooled_t.end(), times[f].begin(), times[f].end());
    pooled_rate.insert(pooled_rate.end(), rates[f].begin(), rates[f].end());
  }
  ASSERT_GT(want_gaps, 10u);
  EXPECT_EQ(split_pooled_at_gaps(pooled_t, pooled_rate, 0.005, 1.5), want_gaps);
  ASSERT_EQ(pooled_rate.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (std::isnan(want[i])) {
      EXPECT_TRUE(std::isnan(pooled_rate[i])) << i;
    } else {
      EXPECT_EQ(pooled_rate[i], want[i]) << i;
    }
  }
  std::vector<double> none{1.0, 2.0};  // no gap: untouched
  EXPECT_EQ(split_pooled_at_gaps(std::vector<double>{0.0, 0.005}, none, 0.005, 1.5), 0u);
  EXPECT_EQ(none, (std::vector<double>{1.0, 2.0}));
}

}  // namespace
