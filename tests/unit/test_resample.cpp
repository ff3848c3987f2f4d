// resample: gyro/resample.h's bins and interpolated grid times on hand-made
// series whose answers are worked out by hand (dyadic times and values, so
// the means and the interpolations are exact).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gyro/resample.h"

namespace {

using gyro::resample_angle;
using gyro::resample_rate;
using gyro::ResampledSeries;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The entries' values with NaN as a marker that EXPECT_EQ on vectors can compare.
std::vector<double> values(const ResampledSeries& r) {
  std::vector<double> v;
  for (const double x : r.value) v.push_back(std::isnan(x) ? -999.0 : x);
  return v;
}
std::vector<double> times(const ResampledSeries& r) {
  std::vector<double> v;
  for (const double x : r.t_s) v.push_back(std::isnan(x) ? -999.0 : x);
  return v;
}
using Counts = std::vector<std::size_t>;

TEST(Resample, RateBinsAreTheMeansOfTheirSamplesWithCounts) {
  // S = 0.5: [0, 0.5) holds 0 and 0.25, [0.5, 1) holds 0.5 (on its edge) and 0.75, ...
  const std::vector<double> t{0.0, 0.25, 0.5, 0.75, 1.0, 1.25};
  const std::vector<double> y{1, 3, 5, 7, 9, 11};
  auto r = resample_rate(t, y, 0.5);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(values(*r), (std::vector<double>{2, 6, 10}));
  EXPECT_EQ(r->count, (Counts{2, 2, 2}));
  EXPECT_EQ(times(*r), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(r->stats.bin_s, 0.5);
  EXPECT_EQ(r->stats.bins, 3u);
  EXPECT_EQ(r->stats.empty_bins, 0u);
  EXPECT_EQ(r->stats.gaps, 0u);
  EXPECT_EQ(r->stats.grids, 1u);
  EXPECT_EQ(r->stats.binned, 6u);
  EXPECT_EQ(r->stats.dropped, 0u);
  EXPECT_EQ(r->stats.mean_samples_per_bin, 2.0);
  EXPECT_EQ(r->stats.white_noise_factor, 1.0);  // every bin holds 2
}

TEST(Resample, TheWhiteNoiseFactorComesFromTheCountsPerBin) {
  // Counts 1 and 3: mean(1/k) = (1 + 1/3) / 2 = 2/3, mean(k) = 2: sqrt(4/3).
  auto r = resample_rate(std::vector<double>{0.0, 1.0, 1.25, 1.5}, std::vector<double>{1, 2, 3, 4}, 1.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->count, (Counts{1, 3}));
  EXPECT_DOUBLE_EQ(r->stats.white_noise_factor, std::sqrt(4.0 / 3.0));
  auto a = resample_angle(std::vector<double>{0.0, 1.0}, std::vector<double>{1, 2}, 1.0);
  ASSERT_TRUE(a);
  EXPECT_TRUE(std::isnan(a->stats.white_noise_factor));  // interpolation is not a bin mean
}

TEST(Resample, TheGridStartsAtTheFirstTimestamp) {
  // t0 = 10.25: bins [10.25, 11.25), [11.25, 12.25).
  const std::vector<double> t{10.25, 11.0, 11.25, 12.0};
  auto r = resample_rate(t, std::vector<double>{1, 2, 4, 8}, 1.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(values(*r), (std::vector<double>{1.5, 6}));
  EXPECT_EQ(times(*r), (std::vector<double>{10.25, 11.25}));
}

TEST(Resample, ASampleOnABinEdgeStartsThatBinDespiteRounding) {
  // 0.3 / 0.1 is 2.9999999999999996: the sample at 0.3 is still bin 3's first.
  const std::vector<double> t{0.0, 0.1, 0.2, 0.3, 0.35};
  auto r = resample_rate(t, std::vector<double>{1, 2, 3, 4, 6}, 0.1);
  ASSERT_TRUE(r);
  EXPECT_EQ(values(*r), (std::vector<double>{1, 2, 3, 5}));
  EXPECT_EQ(r->count, (Counts{1, 1, 1, 2}));
  // Just below an edge by a real amount (a microsecond) stays in the bin before.
  auto below = resample_rate(std::vector<double>{0.0, 0.299999}, std::vector<double>{1, 2}, 0.1);
  ASSERT_TRUE(below);
  EXPECT_EQ(values(*below), (std::vector<double>{1, -999, 2}));
  EXPECT_EQ(below->stats.empty_bins, 1u);
}

TEST(Resample, EmptyBinsAreOneNaNGapThatIsNeverFilled) {
  // S = 1: [0,1) holds 0 and 0.5; [1,2) and [2,3) are empty; 3.5; 4.
  const std::vector<double> t{0.0, 0.5, 3.5, 4.0};
  auto r = resample_rate(t, std::vector<double>{2, 4, 6, 8}, 1.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(values(*r), (std::vector<double>{3, -999, 6, 8}));
  EXPECT_EQ(r->count, (Counts{2, 0, 1, 1}));
  EXPECT_EQ(times(*r), (std::vector<double>{0, 1, 3, 4}));  // the gap at its first empty bin
  EXPECT_EQ(r->stats.bins, 5u);
  EXPECT_EQ(r->stats.empty_bins, 2u);
  EXPECT_EQ(r->stats.gaps, 1u);
  EXPECT_EQ(r->stats.mean_samples_per_bin, 4.0 / 3.0);
}

TEST(Resample, NaNSamplesDoNotCountAndABinOfThemIsEmpty) {
  const std::vector<double> t{0.0, 0.5, 1.0, 1.5, 2.0, 2.5};
  auto r = resample_rate(t, std::vector<double>{1, kNaN, kNaN, kNaN, 5, 7}, 1.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(values(*r), (std::vector<double>{1, -999, 6}));
  EXPECT_EQ(r->count, (Counts{1, 0, 2}));
  EXPECT_EQ(r->stats.binned, 3u);
  EXPECT_EQ(r->stats.dropped, 3u);
  EXPECT_EQ(r->stats.empty_bins, 1u);
  EXPECT_EQ(r->stats.mean_samples_per_bin, 1.5);
}

TEST(Resample, ANonFiniteOrBackwardTimestampStartsANewGrid) {
  // Two pooled files: a NaN separator, then a clock that starts again at 0.
  const std::vector<double> t{0.0, 0.5, kNaN, 10.25, 10.75, 0.0, 0.25};
  auto r = resample_rate(t, std::vector<double>{1, 3, 99, 5, 7, 2, 4}, 1.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(values(*r), (std::vector<double>{2, -999, 6, -999, 3}));
  EXPECT_EQ(times(*r), (std::vector<double>{0, -999, 10.25, -999, 0}));
  EXPECT_EQ(r->stats.grids, 3u);
  EXPECT_EQ(r->stats.bins, 3u);
  EXPECT_EQ(r->stats.empty_bins, 0u);
  EXPECT_EQ(r->stats.dropped, 1u);
  // Equal timestamps are two samples of one bin.
  auto same = resample_rate(std::vector<double>{0, 0, 1}, std::vector<double>{1, 3, 5}, 1.0);
  ASSERT_TRUE(same);
  EXPECT_EQ(values(*same), (std::vector<double>{2, 5}));
}

TEST(Resample, ALongPauseCostsOneEntryNotOnePerBin) {
  auto r = resample_rate(std::vector<double>{0.0, 1e6}, std::vector<double>{1, 2}, 1e-3);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->value.size(), 3u);
  EXPECT_EQ(r->stats.bins, 1'000'000'001u);
  EXPECT_EQ(r->stats.empty_bins, 999'999'999u);
}

TEST(Resample, NoFiniteTimestampGivesAnEmptySeries) {
  for (const auto& t : {std::vector<double>{}, std::vector<double>{kNaN, kNaN}}) {
    auto r = resample_rate(t, std::vector<double>(t.size(), 1.0), 0.5);
    ASSERT_TRUE(r);
    EXPECT_TRUE(r->value.empty());
    EXPECT_EQ(r->stats.grids, 0u);
    EXPECT_EQ(r->stats.mean_samples_per_bin, 0.0);
  }
}

TEST(Resample, BadArgumentsAreRefused) {
  const std::vector<double> t{0, 1}, y{1, 2};
  for (const double s : {0.0, -1.0, kNaN, std::numeric_limits<double>::infinity()}) {
    auto r = resample_rate(t, y, s);
    ASSERT_FALSE(r) << s;
    EXPECT_EQ(r.error().code, gyro::Errc::invalid_argument);
    EXPECT_NE(r.error().message.find("bin length"), std::string::npos) << r.error().message;
    EXPECT_FALSE(resample_angle(t, y, s)) << s;
  }
  auto sizes = resample_rate(t, std::vector<double>{1}, 1.0);
  ASSERT_FALSE(sizes);
  EXPECT_NE(sizes.error().message.find("2 timestamps but 1"), std::string::npos) << sizes.error().message;
  auto tiny = resample_rate(t, y, 1e-300);  // 1e300 bins
  ASSERT_FALSE(tiny);
  EXPECT_NE(tiny.error().message.find("longer bin length"), std::string::npos) << tiny.error().message;
}

TEST(Resample, AngleIsInterpolatedLinearlyAtTheGridTimes) {
  // Steps of 0.375 <= S = 0.5. g = 0.5 lies between (0.375, 3) and (0.75, 6):
  // 3 + 3 * 0.125 / 0.375 = 4; g = 1 between (0.75, 6) and (1.125, 3):
  // 6 - 3 * 0.25 / 0.375 = 4; g = 0 and g = 1.5 are samples.
  const std::vector<double> t{0.0, 0.375, 0.75, 1.125, 1.5};
  auto r = resample_angle(t, std::vector<double>{0, 3, 6, 3, 0}, 0.5);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->value.size(), 4u);
  EXPECT_EQ(r->value[0], 0.0);
  EXPECT_DOUBLE_EQ(r->value[1], 4.0);
  EXPECT_DOUBLE_EQ(r->value[2], 4.0);
  EXPECT_EQ(r->value[3], 0.0);
  EXPECT_EQ(times(*r), (std::vector<double>{0, 0.5, 1.0, 1.5}));
  EXPECT_EQ(r->count, (Counts{2, 1, 1, 1}));  // samples in [g, g + S)
  EXPECT_EQ(r->stats.bins, 4u);
  EXPECT_EQ(r->stats.empty_bins, 0u);
  EXPECT_EQ(r->stats.mean_samples_per_bin, 5.0 / 4.0);
}

TEST(Resample, AngleStepOfExactlySIsInterpolatedAndAGridTimeOnASampleTakesIt) {
  // g = 0.5 inside the step (0.25, 0.75) of exactly S: 2 + 4 * 0.5 = 4.
  auto r = resample_angle(std::vector<double>{0.0, 0.25, 0.75}, std::vector<double>{1, 2, 6}, 0.5);
  ASSERT_TRUE(r);
  EXPECT_EQ(values(*r), (std::vector<double>{1, 4}));
  // Decimal steps of S (0.1 each, as a log writes them) stay on the line too.
  auto d = resample_angle(std::vector<double>{0.0, 0.1, 0.2, 0.3}, std::vector<double>{0, 1, 2, 3}, 0.1);
  ASSERT_TRUE(d);
  EXPECT_EQ(values(*d), (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(d->stats.empty_bins, 0u);
}

TEST(Resample, AngleIsNeverInterpolatedAcrossAStepLongerThanS) {
  // The step (0.5, 2.0) is 1.5 > S = 0.5: g = 1.0 and 1.5 are one gap.
  const std::vector<double> t{0.0, 0.25, 0.5, 2.0, 2.25};
  auto r = resample_angle(t, std::vector<double>{0, 1, 2, 8, 9}, 0.5);
  ASSERT_TRUE(r);
  EXPECT_EQ(values(*r), (std::vector<double>{0, 2, -999, 8}));
  EXPECT_EQ(times(*r), (std::vector<double>{0, 0.5, 1.0, 2.0}));
  EXPECT_EQ(r->count, (Counts{2, 1, 0, 2}));
  EXPECT_EQ(r->stats.bins, 5u);
  EXPECT_EQ(r->stats.empty_bins, 2u);
  EXPECT_EQ(r->stats.gaps, 1u);
  EXPECT_EQ(r->stats.mean_samples_per_bin, 5.0 / 3.0);
}

TEST(Resample, AngleIsNeverInterpolatedAcrossANaN) {
  // g = 0.5 is the NaN sample's time: (0.25, 1) and (0.75, 3) do not bracket it.
  const std::vector<double> t{0.0, 0.25, 0.5, 0.75, 1.0};
  auto r = resample_angle(t, std::vector<double>{0, 1, kNaN, 3, 4}, 0.5);
  ASSERT_TRUE(r);
  EXPECT_EQ(values(*r), (std::vector<double>{0, -999, 4}));
  EXPECT_EQ(r->count, (Counts{2, 1, 1}));
  EXPECT_EQ(r->stats.dropped, 1u);
  EXPECT_EQ(r->stats.empty_bins, 1u);
}

TEST(Resample, AngleGridRestartsWhereTimeDoesNotIncrease) {
  const std::vector<double> t{0.0, 0.5, 0.5, 1.0, kNaN, 4.0, 4.5};
  auto r = resample_angle(t, std::vector<double>{0, 1, 7, 8, 0, 2, 3}, 0.5);
  ASSERT_TRUE(r);
  EXPECT_EQ(values(*r), (std::vector<double>{0, 1, -999, 7, 8, -999, 2, 3}));
  EXPECT_EQ(times(*r), (std::vector<double>{0, 0.5, -999, 0.5, 1.0, -999, 4.0, 4.5}));
  EXPECT_EQ(r->stats.grids, 3u);
}

}  // namespace
