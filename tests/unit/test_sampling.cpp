// sampling: the time-step statistics of gyro/sampling.h on hand-made
// timestamp vectors whose answers are counted by hand (dyadic steps, so the
// differences are exact).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include "gyro/sampling.h"

namespace {

using gyro::measure_sampling;
using gyro::SamplingStats;
using gyro::steps_keep_tau;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// t_0 = 0 and then the given steps.
std::vector<double> from_steps(const std::vector<double>& steps) {
  std::vector<double> t{0.0};
  for (const double d : steps) t.push_back(t.back() + d);
  return t;
}

TEST(Sampling, RegularStepsAreOneSegment) {
  const std::vector<double> t = from_steps(std::vector<double>(200, 0.25));  // 201 timestamps
  const SamplingStats s = measure_sampling(t, 1.5);
  EXPECT_EQ(s.timestamps, 201u);
  EXPECT_EQ(s.steps, 200u);
  EXPECT_EQ(s.median_step_s, 0.25);
  EXPECT_EQ(s.p01_step_s, 0.25);
  EXPECT_EQ(s.p99_step_s, 0.25);
  EXPECT_EQ(s.window_low_s, 0.25 / 1.5);
  EXPECT_EQ(s.window_high_s, 0.375);
  EXPECT_EQ(s.outside_window, 0u);
  EXPECT_EQ(s.outside_share, 0.0);
  EXPECT_EQ(s.non_increasing, 0u);
  EXPECT_EQ(s.segments, 1u);
  EXPECT_EQ(s.longest_segment_samples, 201u);
  EXPECT_EQ(s.longest_segment_s, 50.0);
  EXPECT_EQ(s.gap_factor, 1.5);
  EXPECT_TRUE(steps_keep_tau(s));
}

TEST(Sampling, JitterInsideTheWindowKeepsOneSegment) {
  // 100 steps: 50 of 1.0, 25 of 0.75, 25 of 1.25 (all inside [1/1.5, 1.5]).
  std::vector<double> steps;
  for (int i = 0; i < 25; ++i) {
    steps.push_back(1.0);
    steps.push_back(0.75);
    steps.push_back(1.0);
    steps.push_back(1.25);
  }
  const SamplingStats s = measure_sampling(from_steps(steps), 1.5);
  EXPECT_EQ(s.steps, 100u);
  EXPECT_EQ(s.median_step_s, 1.0);  // sorted index 50
  EXPECT_EQ(s.p01_step_s, 0.75);    // index floor(0.99) = 0
  EXPECT_EQ(s.p99_step_s, 1.25);    // index floor(98.01) = 98
  EXPECT_EQ(s.accepted_p01_step_s, 0.75);
  EXPECT_EQ(s.accepted_p99_step_s, 1.25);
  EXPECT_EQ(s.outside_window, 0u);
  EXPECT_EQ(s.segments, 1u);
  EXPECT_EQ(s.longest_segment_samples, 101u);
  EXPECT_EQ(s.longest_segment_s, 100.0);
  EXPECT_TRUE(steps_keep_tau(s));
}

/// Bursts: 4 steps of 0.25 s, then a 4 s pause; 10 bursts (50 steps).
std::vector<double> bursts() {
  std::vector<double> steps;
  for (int b = 0; b < 10; ++b) {
    for (int i = 0; i < 4; ++i) steps.push_back(0.25);
    steps.push_back(4.0);
  }
  steps.pop_back();  // end on a burst: 49 steps, 9 pauses
  return from_steps(steps);
}

TEST(Sampling, BurstsWithPausesSplitIntoShortSegments) {
  const SamplingStats s = measure_sampling(bursts(), 1.5);
  EXPECT_EQ(s.timestamps, 50u);
  EXPECT_EQ(s.steps, 49u);
  EXPECT_EQ(s.median_step_s, 0.25);
  EXPECT_EQ(s.p01_step_s, 0.25);
  EXPECT_EQ(s.p99_step_s, 4.0);  // index floor(0.99 * 48) = 47 of 40 x 0.25, 9 x 4
  EXPECT_EQ(s.outside_window, 9u);
  EXPECT_DOUBLE_EQ(s.outside_share, 9.0 / 49.0);
  EXPECT_EQ(s.segments, 10u);
  EXPECT_EQ(s.longest_segment_samples, 5u);
  EXPECT_EQ(s.longest_segment_s, 1.0);
  // The default window keeps only the 0.25 s steps: tau stays right.
  EXPECT_EQ(s.accepted_p99_step_s, 0.25);
  EXPECT_TRUE(steps_keep_tau(s));
}

TEST(Sampling, AWideGapFactorThatAcceptsThePausesIsRefused) {
  const SamplingStats s = measure_sampling(bursts(), 1e6);
  EXPECT_EQ(s.outside_window, 0u);
  EXPECT_EQ(s.segments, 1u);
  EXPECT_EQ(s.longest_segment_samples, 50u);
  EXPECT_EQ(s.longest_segment_s, 46.0);  // 40 x 0.25 + 9 x 4
  EXPECT_EQ(s.accepted_p01_step_s, 0.25);
  EXPECT_EQ(s.accepted_p99_step_s, 4.0);
  EXPECT_FALSE(steps_keep_tau(s));
  // Just past the bound: 1.5 x median is the last step kept as tau0.
  std::vector<double> steps(98, 1.0);
  steps.push_back(1.5);
  steps.push_back(1.5);
  EXPECT_TRUE(steps_keep_tau(measure_sampling(from_steps(steps), 2.0)));
  steps.back() = steps[98] = 1.625;
  EXPECT_FALSE(steps_keep_tau(measure_sampling(from_steps(steps), 2.0)));
}

TEST(Sampling, AStepBackwardsIsCountedAndSplits) {
  // 0, 1, 2, 3, 2.5 (back), 3.5, 4.5
  const std::vector<double> t{0, 1, 2, 3, 2.5, 3.5, 4.5};
  const SamplingStats s = measure_sampling(t, 1.5);
  EXPECT_EQ(s.steps, 6u);
  EXPECT_EQ(s.non_increasing, 1u);
  EXPECT_EQ(s.median_step_s, 1.0);  // of the 5 increasing steps
  EXPECT_EQ(s.outside_window, 1u);
  EXPECT_DOUBLE_EQ(s.outside_share, 1.0 / 6.0);
  EXPECT_EQ(s.segments, 2u);
  EXPECT_EQ(s.longest_segment_samples, 4u);
  EXPECT_EQ(s.longest_segment_s, 3.0);
  // A clock that stands still (a repeated timestamp) is non-increasing too.
  EXPECT_EQ(measure_sampling(std::vector<double>{0, 1, 1, 2}, 1.5).non_increasing, 1u);
}

TEST(Sampling, NaNTimestampsAreDroppedAndSplit) {
  const std::vector<double> t{0, 0.5, 1.0, kNaN, 2.0, 2.5, 3.0, 3.5, kNaN};
  const SamplingStats s = measure_sampling(t, 1.5);
  EXPECT_EQ(s.non_finite, 2u);
  EXPECT_EQ(s.timestamps, 7u);
  EXPECT_EQ(s.steps, 5u);  // none spans the NaN
  EXPECT_EQ(s.median_step_s, 0.5);
  EXPECT_EQ(s.outside_window, 0u);
  EXPECT_EQ(s.segments, 2u);
  EXPECT_EQ(s.longest_segment_samples, 4u);
  EXPECT_EQ(s.longest_segment_s, 1.5);
}

TEST(Sampling, FewerThanTwoTimestampsGiveNoStatistics) {
  for (const std::vector<double>& t : {std::vector<double>{}, std::vector<double>{3.0},
                                       std::vector<double>{kNaN}, std::vector<double>{1.0, kNaN, 2.0}}) {
    const SamplingStats s = measure_sampling(t, 1.5);
    EXPECT_EQ(s.steps, 0u);
    EXPECT_TRUE(std::isnan(s.median_step_s));
    EXPECT_TRUE(std::isnan(s.p01_step_s));
    EXPECT_TRUE(std::isnan(s.p99_step_s));
    EXPECT_TRUE(std::isnan(s.window_low_s));
    EXPECT_EQ(s.outside_share, 0.0);
    EXPECT_EQ(s.segments, s.timestamps);
    EXPECT_EQ(s.longest_segment_samples, s.timestamps > 0 ? 1u : 0u);
    EXPECT_EQ(s.longest_segment_s, 0.0);
    EXPECT_FALSE(steps_keep_tau(s));
  }
  // Only a step backwards: no median, so the step is outside and splits.
  const SamplingStats back = measure_sampling(std::vector<double>{1.0, 0.0}, 1.5);
  EXPECT_EQ(back.steps, 1u);
  EXPECT_EQ(back.non_increasing, 1u);
  EXPECT_TRUE(std::isnan(back.median_step_s));
  EXPECT_EQ(back.outside_window, 1u);
  EXPECT_EQ(back.segments, 2u);
}

/// The rank statistics by their definition (every step sorted), to check
/// measure_sampling, which counts the distinct steps of a regular clock
/// instead of keeping them all.
struct RankStats {
  double median, p01, p99, accepted_p01, accepted_p99, min, max;
};
RankStats by_sorting(const std::vector<double>& t, double gap_factor) {
  std::vector<double> inc;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (std::isfinite(t[i]) && std::isfinite(t[i - 1]) && t[i] > t[i - 1]) inc.push_back(t[i] - t[i - 1]);
  }
  std::sort(inc.begin(), inc.end());
  auto rank = [](const std::vector<double>& v, double q) {
    return v[static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)))];
  };
  RankStats r{inc[inc.size() / 2], rank(inc, 0.01), rank(inc, 0.99), 0, 0, inc.front(), inc.back()};
  std::vector<double> acc;
  for (const double d : inc) {
    if (d >= r.median / gap_factor && d <= r.median * gap_factor) acc.push_back(d);
  }
  r.accepted_p01 = rank(acc, 0.01);
  r.accepted_p99 = rank(acc, 0.99);
  return r;
}

TEST(Sampling, RankStatisticsAreThoseOfEveryStepSortedFewOrManyDistinctSteps) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4);
  for (const bool few : {true, false}) {
    // few: a 5 ms clock written with 6 decimals (tens of distinct doubles,
    // from the rounding of t), with pauses and a NaN; many: every step its own.
    std::vector<double> t;
    for (int k = 0; k < 200000; ++k) {
      const double ideal = k * 0.005 + (k > 150000 ? 0.5 : 0.0) + (few ? 0.0 : 0.005 * jitter(rng) * 0.2);
      t.push_back(few ? std::round(ideal * 1e6) / 1e6 : ideal);
      if (k % 50000 == 49999) t.push_back(kNaN);
    }
    for (const double g : {1.5, 1.0001, 3.0}) {
      const SamplingStats s = measure_sampling(t, g);
      const RankStats want = by_sorting(t, g);
      EXPECT_EQ(s.median_step_s, want.median) << few << " " << g;
      EXPECT_EQ(s.p01_step_s, want.p01) << few << " " << g;
      EXPECT_EQ(s.p99_step_s, want.p99) << few << " " << g;
      EXPECT_EQ(s.accepted_p01_step_s, want.accepted_p01) << few << " " << g;
      EXPECT_EQ(s.accepted_p99_step_s, want.accepted_p99) << few << " " << g;
      EXPECT_EQ(s.min_step_s, want.min) << few << " " << g;
      EXPECT_EQ(s.max_step_s, want.max) << few << " " << g;
      EXPECT_EQ(s.non_finite, 4u);
    }
  }
}

TEST(Sampling, ALongSeriesCountsAsOneWhereverItIsCut) {
  // Over 3 * 2^20 timestamps (the first pass shares chunks of 2^20 among
  // threads): a NaN on each side of the first cut, a step back across the
  // second, a repeated timestamp and a pause. Every count is the one a
  // single walk over the series gives.
  constexpr std::size_t kCut = std::size_t{1} << 20;
  std::vector<double> t;
  for (std::size_t k = 0; k < 3 * kCut + 1000; ++k)
    t.push_back(std::round(static_cast<double>(k) * 5000.0) / 1e6);
  t[kCut - 1] = kNaN;
  t[kCut] = kNaN;
  t[2 * kCut] = t[2 * kCut - 1] - 0.001;                              // back across the cut
  t[2 * kCut + 10] = t[2 * kCut + 9];                                 // the clock stands still
  for (std::size_t k = 3 * kCut - 5; k < t.size(); ++k) t[k] += 2.0;  // a pause just before the last cut
  std::size_t timestamps = 0, non_finite = 0, steps = 0, non_increasing = 0, outside = 0, segments = 0,
              longest = 0, run = 0;
  const SamplingStats s = measure_sampling(t, 1.5);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) {
      ++non_finite;
      segments += run > 0;
      longest = std::max(longest, run);
      run = 0;
      continue;
    }
    ++timestamps;
    if (i > 0 && std::isfinite(t[i - 1])) {
      ++steps;
      const double dt = t[i] - t[i - 1];
      non_increasing += !(dt > 0);
      if (!(dt >= s.window_low_s && dt <= s.window_high_s)) {
        ++outside;
        segments += run > 0;
        longest = std::max(longest, run);
        run = 0;
      }
    }
    ++run;
  }
  segments += run > 0;
  longest = std::max(longest, run);
  EXPECT_NEAR(s.median_step_s, 0.005, 1e-9);
  EXPECT_EQ(s.timestamps, timestamps);
  EXPECT_EQ(s.non_finite, non_finite);
  EXPECT_EQ(s.non_finite, 2u);
  EXPECT_EQ(s.steps, steps);
  EXPECT_EQ(s.non_increasing, non_increasing);
  EXPECT_EQ(s.non_increasing, 2u);
  EXPECT_EQ(s.outside_window, outside);
  EXPECT_EQ(s.outside_window, 5u);  // back, the step after it, standing, after it, the pause
  EXPECT_EQ(s.segments, segments);
  EXPECT_EQ(s.segments, 7u);
  EXPECT_EQ(s.longest_segment_samples, longest);
}

}  // namespace
