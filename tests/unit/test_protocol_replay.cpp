// test_protocol_replay.cpp: the paper's protocol replayed on a rate series
// (gyro/protocol_replay.h), against runs integrated by hand here in plain
// double arithmetic, and the windows: tiling, overlap, missing slots and
// gaps skipped and counted, the calibration interval's check, a record too
// short for one run, the maximum over groups of rounds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "gyro/binary16.h"
#include "gyro/protocol_replay.h"

namespace {

using gyro::RateSeries;
using gyro::RateSeriesBuilder;
using gyro::ReplayProtocol;

/// A series of `raw` LSB one slot every `step_us`, built as the command
/// does (rates at 131 LSB per deg/s).
RateSeries series_of(const std::vector<int>& raw, std::uint32_t step_us = 1000, std::string name = "s.csv") {
  RateSeriesBuilder b(std::move(name), step_us, 131.0);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    auto r = b.add(static_cast<double>(i) * step_us * 1e-6, raw[i] / 131.0);
    EXPECT_TRUE(r) << r.error().message;
  }
  return b.finish();
}

/// A pseudo-random still sensor: bias 20 LSB, a slow swing and noise.
std::vector<int> still_raw(std::size_t n, std::uint32_t seed) {
  std::vector<int> v(n);
  std::uint32_t x = seed;
  for (std::size_t i = 0; i < n; ++i) {
    x = x * 1664525u + 1013904223u;
    v[i] = 20 + static_cast<int>((x >> 16) % 21) - 10 +
           static_cast<int>(5 * std::sin(0.01 * static_cast<double>(i)));
  }
  return v;
}

struct HandFit {
  double intercept, slope, r2;
};

/// The protocol by hand: bias the mean of N samples `stride` slots apart
/// from slot `start`; yaw(t) the rectangle sum of (raw - bias) / 131 * step
/// over the slots after the N-th one up to t; |yaw| at k * interval fitted
/// by the textbook least squares.
HandFit by_hand(const std::vector<int>& raw, std::size_t start, int n, std::size_t stride, int readings,
                std::size_t reading_slots, double step_s) {
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += raw[start + static_cast<std::size_t>(i) * stride];
  const double bias = sum / n;
  const std::size_t done = start + static_cast<std::size_t>(n - 1) * stride;
  std::vector<double> t, y;
  double yaw = 0;
  std::size_t j = done;
  for (int k = 0; k < readings; ++k) {
    const std::size_t last = done + static_cast<std::size_t>(k) * reading_slots;
    while (j < last) {
      ++j;
      yaw += (raw[j] - bias) / 131.0 * step_s;
    }
    t.push_back(static_cast<double>(static_cast<std::size_t>(k) * reading_slots) * step_s);
    y.push_back(std::fabs(yaw));
  }
  double mt = 0, my = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    mt += t[i];
    my += y[i];
  }
  mt /= static_cast<double>(t.size());
  my /= static_cast<double>(t.size());
  double stt = 0, sty = 0, syy = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    stt += (t[i] - mt) * (t[i] - mt);
    sty += (t[i] - mt) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  const double slope = sty / stt;
  return {my - slope * mt, slope, syy > 0 ? sty * sty / (stt * syy) : 1.0};
}

ReplayProtocol small_protocol() {
  ReplayProtocol p;
  p.samples = {3};
  p.readings = 40;
  p.reading_interval_us = 3000;      // 3 slots at 1 ms
  p.calibration_interval_us = 2000;  // every 2nd slot
  p.rounds = 2;
  return p;
}

TEST(ProtocolReplay, RunsMatchTheProtocolIntegratedByHand) {
  const std::vector<int> raw = still_raw(1000, 7);
  const RateSeries s = series_of(raw);
  const ReplayProtocol p = small_protocol();
  auto r = gyro::replay_protocol(std::span<const RateSeries>(&s, 1), p);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->conditions.size(), 1u);
  const gyro::ReplayCondition& c = r->conditions[0];
  // (3 - 1) * 2 + 1 calibration slots, then 39 readings * 3 slots.
  EXPECT_EQ(c.window_slots, 5u + 39u * 3u);
  EXPECT_EQ(c.windows, 1000u / 122u);
  EXPECT_EQ(c.skipped_windows, 0u);
  ASSERT_EQ(c.runs.size(), c.windows);
  for (std::size_t w = 0; w < c.runs.size(); ++w) {
    const HandFit h = by_hand(raw, w * 122, 3, 2, 40, 3, 0.001);
    // The micro-degree rounding of each reading moves the fit by < 1e-6.
    EXPECT_NEAR(c.runs[w].intercept_deg, h.intercept, 1e-6) << w;
    EXPECT_NEAR(c.runs[w].slope_dps, h.slope, 1e-5) << w;
    EXPECT_NEAR(c.runs[w].r2, h.r2, 1e-4) << w;
    EXPECT_EQ(c.runs[w].round, static_cast<int>(w) + 1);
    EXPECT_EQ(c.runs[w].samples, 3);
    EXPECT_EQ(c.runs[w].points, 40u);
    EXPECT_DOUBLE_EQ(c.run_start_s[w], static_cast<double>(w * 122) * 0.001);
    EXPECT_NE(c.runs[w].source.find("s.csv: window " + std::to_string(w + 1) + " "), std::string::npos)
        << c.runs[w].source;
  }
}

TEST(ProtocolReplay, Binary16ReadingsAreThePaperFramesRounding) {
  // A steady 1 LSB offset after a zero-bias calibration: yaw(t) = t / 131
  // deg exactly, each reading binary16-rounded (exactly representable steps
  // differ from the micro-degree ones).
  std::vector<int> raw(200, 0);
  for (std::size_t i = 5; i < raw.size(); ++i) raw[i] = 1;
  const RateSeries s = series_of(raw);
  ReplayProtocol p = small_protocol();
  p.samples = {3};
  p.readings = 60;
  p.yaw = gyro::ReplayYaw::binary16;
  auto r = gyro::replay_protocol(std::span<const RateSeries>(&s, 1), p);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->conditions[0].runs.size(), 1u);
  // By hand: reading k holds 3k slots of 1 LSB for 1 ms each.
  double mt = 0, my = 0;
  std::vector<double> t, y;
  for (int k = 0; k < 60; ++k) {
    const float yaw_f = static_cast<float>(3.0 * k * 0.001 / 131.0);
    t.push_back(0.003 * k);
    y.push_back(gyro::binary16_to_double(gyro::binary16_from_double(static_cast<double>(yaw_f))));
    mt += t.back();
    my += y.back();
  }
  mt /= 60;
  my /= 60;
  double stt = 0, sty = 0;
  for (std::size_t k = 0; k < 60; ++k) {
    stt += (t[k] - mt) * (t[k] - mt);
    sty += (t[k] - mt) * (y[k] - my);
  }
  EXPECT_NEAR(r->conditions[0].runs[0].slope_dps, sty / stt, 1e-9);
  EXPECT_NEAR(r->conditions[0].runs[0].slope_dps, 1.0 / 131.0, 2e-4);  // the rate, after rounding
}

TEST(ProtocolReplay, WindowsWithALostSlotOrAGapAreSkippedAndCounted) {
  std::vector<int> raw = still_raw(122 * 4, 3);
  RateSeriesBuilder b("g.csv", 1000, 131.0);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (i == 130) continue;                                        // a gap in window 2: no row at all
    const double rate = i == 400 ? std::nan("") : raw[i] / 131.0;  // a lost slot in window 4
    ASSERT_TRUE(b.add(static_cast<double>(i) * 0.001, rate));
  }
  const RateSeries s = b.finish();
  EXPECT_EQ(s.gap_slots, 1u);
  EXPECT_EQ(s.lost_slots, 1u);
  auto r = gyro::replay_protocol(std::span<const RateSeries>(&s, 1), small_protocol());
  ASSERT_TRUE(r) << r.error().message;
  const gyro::ReplayCondition& c = r->conditions[0];
  EXPECT_EQ(c.windows, 4u);
  EXPECT_EQ(c.skipped_windows, 2u);
  ASSERT_EQ(c.runs.size(), 2u);
  EXPECT_NE(c.runs[0].source.find("window 1 "), std::string::npos);
  EXPECT_NE(c.runs[1].source.find("window 3 "), std::string::npos);
  EXPECT_EQ(c.runs[1].round, 2);  // rounds count the runs, not the windows
  const HandFit h = by_hand(raw, 244, 3, 2, 40, 3, 0.001);
  EXPECT_NEAR(c.runs[1].slope_dps, h.slope, 1e-5);
}

TEST(ProtocolReplay, HalfOverlapStartsAWindowEveryHalfWindow) {
  const std::vector<int> raw = still_raw(1000, 11);
  const RateSeries s = series_of(raw);
  ReplayProtocol p = small_protocol();
  p.overlap = gyro::ReplayOverlap::half;
  auto r = gyro::replay_protocol(std::span<const RateSeries>(&s, 1), p);
  ASSERT_TRUE(r) << r.error().message;
  const gyro::ReplayCondition& c = r->conditions[0];
  EXPECT_EQ(c.windows, (1000u - 122u) / 61u + 1u);
  ASSERT_GE(c.runs.size(), 2u);
  EXPECT_NEAR(c.runs[1].slope_dps, by_hand(raw, 61, 3, 2, 40, 3, 0.001).slope, 1e-5);
}

TEST(ProtocolReplay, ACalibrationIntervalOffTheStepIsAnErrorListingThePossibleOnes) {
  const RateSeries s = series_of(still_raw(500, 1), 2000);
  ReplayProtocol p = small_protocol();
  p.calibration_interval_us = 5000;
  auto r = gyro::replay_protocol(std::span<const RateSeries>(&s, 1), p);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::invalid_argument);
  EXPECT_NE(r.error().message.find("not a multiple of the recording's step (2 ms)"), std::string::npos)
      << r.error().message;
  EXPECT_NE(r.error().message.find("possible: 2, 4, 6, 8, 10, 12, ... 60 ms"), std::string::npos)
      << r.error().message;
  const std::vector<std::uint32_t> v = gyro::possible_calibration_intervals_us(2000);
  ASSERT_EQ(v.size(), 30u);
  EXPECT_EQ(v.front(), 2000u);
  EXPECT_EQ(v.back(), 60000u);
  EXPECT_EQ(gyro::possible_calibration_intervals_us(400).front(), 1200u);  // the firmware's 1 ms minimum
}

TEST(ProtocolReplay, ARecordTooShortForOneRunSaysSoForThatN) {
  const RateSeries s = series_of(still_raw(300, 5));
  ReplayProtocol p = small_protocol();
  p.samples = {3, 100};  // N = 100 needs 199 + 117 = 316 slots
  auto r = gyro::replay_protocol(std::span<const RateSeries>(&s, 1), p);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->conditions.size(), 2u);
  EXPECT_TRUE(r->conditions[0].too_short.empty());
  EXPECT_FALSE(r->conditions[0].runs.empty());
  EXPECT_EQ(r->conditions[1].windows, 0u);
  EXPECT_TRUE(r->conditions[1].runs.empty());
  EXPECT_NE(r->conditions[1].too_short.find("N = 100: the record (0.300 s"), std::string::npos)
      << r->conditions[1].too_short;
  EXPECT_NE(r->conditions[1].too_short.find("shorter than one run (0.316 s"), std::string::npos)
      << r->conditions[1].too_short;
}

TEST(ProtocolReplay, MaxOverRoundsIsTakenOverGroupsOfConsecutiveRuns) {
  const RateSeries s = series_of(still_raw(122 * 5, 9));
  ReplayProtocol p = small_protocol();
  p.rounds = 2;
  auto r = gyro::replay_protocol(std::span<const RateSeries>(&s, 1), p);
  ASSERT_TRUE(r) << r.error().message;
  const gyro::ReplayCondition& c = r->conditions[0];
  ASSERT_EQ(c.runs.size(), 5u);
  ASSERT_EQ(c.groups.size(), 2u);  // the fifth run alone is no group
  EXPECT_EQ(c.groups[0].first_round, 1);
  EXPECT_EQ(c.groups[1].first_round, 3);
  EXPECT_DOUBLE_EQ(c.groups[0].max_slope_dps, std::max(c.runs[0].slope_dps, c.runs[1].slope_dps));
  EXPECT_DOUBLE_EQ(c.groups[1].max_slope_dps, std::max(c.runs[2].slope_dps, c.runs[3].slope_dps));
  ASSERT_TRUE(c.max_over_rounds_mean_dps);
  EXPECT_DOUBLE_EQ(*c.max_over_rounds_mean_dps, (c.groups[0].max_slope_dps + c.groups[1].max_slope_dps) / 2);
  EXPECT_TRUE(c.max_over_rounds_se_dps);
}

TEST(ProtocolReplay, WindowsNeverSpanTwoRecordings) {
  const std::vector<RateSeries> two{series_of(still_raw(200, 1), 1000, "a.csv"),
                                    series_of(still_raw(200, 2), 1000, "b.csv")};
  auto r = gyro::replay_protocol(two, small_protocol());
  ASSERT_TRUE(r) << r.error().message;
  const gyro::ReplayCondition& c = r->conditions[0];
  ASSERT_EQ(c.runs.size(), 2u);  // one 122-slot window in each 200-slot file, none across
  EXPECT_EQ(c.run_series[0], 0u);
  EXPECT_EQ(c.run_series[1], 1u);
  EXPECT_EQ(c.runs[1].source.rfind("b.csv: window 1 ", 0), 0u);
}

TEST(ProtocolReplay, BadInputsAreErrorsThatSayWhat) {
  RateSeriesBuilder b("irr.csv", 1000, 131.0);
  ASSERT_TRUE(b.add(0.0, 0.1));
  auto off = b.add(0.0015, 0.1);  // half a step off the grid
  ASSERT_FALSE(off);
  EXPECT_NE(off.error().message.find("irr.csv: row 2"), std::string::npos) << off.error().message;
  EXPECT_NE(off.error().message.find("--resample"), std::string::npos);
  ASSERT_TRUE(b.add(0.001, 0.1));
  auto back = b.add(0.001, 0.1);
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("not after the previous row"), std::string::npos);
  auto jump = b.add(1e7, 0.1);  // 1e10 slots later: a clock jump, not a gap to allocate
  ASSERT_FALSE(jump);
  EXPECT_NE(jump.error().message.find("split the recording"), std::string::npos) << jump.error().message;
  auto big = b.add(0.002, 300.0);  // 39300 LSB
  ASSERT_FALSE(big);
  EXPECT_NE(big.error().message.find("int16"), std::string::npos);

  const RateSeries s = series_of(still_raw(300, 5));
  ReplayProtocol p = small_protocol();
  p.samples = {0};
  EXPECT_FALSE(gyro::replay_protocol(std::span<const RateSeries>(&s, 1), p));
  p.samples = {3, 3};
  EXPECT_FALSE(gyro::replay_protocol(std::span<const RateSeries>(&s, 1), p));
  p = small_protocol();
  p.readings = 1;
  EXPECT_FALSE(gyro::replay_protocol(std::span<const RateSeries>(&s, 1), p));
  EXPECT_FALSE(gyro::replay_protocol(std::span<const RateSeries>(), small_protocol()));
  const std::vector<RateSeries> mixed{series_of(still_raw(50, 1), 1000), series_of(still_raw(50, 1), 2000)};
  auto m = gyro::replay_protocol(mixed, small_protocol());
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("step"), std::string::npos);
}

}  // namespace
