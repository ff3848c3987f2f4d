// test_allan_noise_from_fit.cpp: each Allan point's noise type from the
// fitted terms (gyro/allan_noise_from_fit.h), its EDF and interval as
// allan_from_rate() computes them for that type.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "allan_testdata.h"
#include "gyro/allan.h"
#include "gyro/allan_noise_from_fit.h"
#include "gyro/filter_bend.h"
#include "gyro/noise_terms.h"
#include "gyro/sensor_model.h"
#include "gyro/stream_filter.h"
#include "sensor_model_stream.h"

namespace {

using gyro::NoiseTerm;
using gyro::NoiseTerms;
using gyro::PowerLawNoise;

/// Terms whose regions are each a decade or more wide: Q up to 3e-4 s, N
/// to 25 s, B to 1.2e3 s, K to 1.7e5 s, R beyond.
NoiseTerms separated_terms() {
  NoiseTerms t;
  t.quantization_deg = 1e-4;            // 3 Q^2/tau^2 = N^2/tau at tau = 3e-4 s
  t.angle_random_walk_dps_rthz = 1e-2;  // N^2/tau = (2 ln 2/pi) B^2 at tau = 25 s
  t.bias_instability_dps = 3e-3;        // (2 ln 2/pi) B^2 = K^2 tau/3 at tau = 1.19e3 s
  t.rate_random_walk_dps_rts = 1e-4;    // K^2 tau/3 = R^2 tau^2/2 at tau = 1.67e5 s
  t.rate_ramp_dps2 = 2e-7;
  return t;
}

/// A hand-made curve following `terms` at taus 1e-4 .. 1e7 s (tau0 1e-4 s),
/// one segment of `points` angle points.
gyro::AllanCurve model_curve(const NoiseTerms& terms, std::size_t points) {
  gyro::AllanCurve c;
  c.tau0_s = 1e-4;
  c.segment_points = {points};
  c.confidence = 0.6826894921370859;
  for (double m = 1; m <= 1e11; m *= 1.4) {
    gyro::AllanPoint p;
    p.m = static_cast<std::uint64_t>(std::llround(m));
    if (!c.points.empty() && c.points.back().m == p.m) continue;
    p.tau_s = static_cast<double>(p.m) * c.tau0_s;
    p.adev_dps = gyro::noise_model_adev(terms, p.tau_s);
    p.terms = points > 2 * p.m ? points - 2 * p.m : 0;
    c.points.push_back(p);
  }
  return c;
}

TEST(AllanNoiseFromFit, EachTermMapsToItsPowerLawNoise) {
  EXPECT_EQ(gyro::noise_of_term(NoiseTerm::quantization), PowerLawNoise::white_phase);
  EXPECT_EQ(gyro::noise_of_term(NoiseTerm::angle_random_walk), PowerLawNoise::white_rate);
  EXPECT_EQ(gyro::noise_of_term(NoiseTerm::bias_instability), PowerLawNoise::flicker_rate);
  EXPECT_EQ(gyro::noise_of_term(NoiseTerm::rate_random_walk), PowerLawNoise::random_walk_rate);
  EXPECT_EQ(gyro::noise_of_term(NoiseTerm::rate_ramp), PowerLawNoise::random_walk_rate);
}

TEST(AllanNoiseFromFit, EachRegionOfAKnownModelGetsItsTermsType) {
  // Setup: a curve that is exactly the model of five well separated terms,
  // from a long enough series that every tau has an EDF.
  const NoiseTerms terms = separated_terms();
  gyro::AllanCurve c = model_curve(terms, std::size_t{1} << 40);
  // Act.
  ASSERT_TRUE(gyro::set_noise_from_fit(c, terms));
  // Check: deep inside each region, that region's type; the types never go
  // back as tau grows (the terms' slopes increase in the order they are
  // named); each of the five terms' regions is seen.
  auto type_at = [&](double tau) {
    for (const gyro::AllanPoint& p : c.points)
      if (p.tau_s >= tau) return p.noise;
    return c.points.back().noise;
  };
  EXPECT_EQ(type_at(1e-4), PowerLawNoise::white_phase);
  EXPECT_EQ(type_at(0.1), PowerLawNoise::white_rate);
  EXPECT_EQ(type_at(200), PowerLawNoise::flicker_rate);
  EXPECT_EQ(type_at(1e4), PowerLawNoise::random_walk_rate);
  EXPECT_EQ(type_at(1e7), PowerLawNoise::random_walk_rate);
  EXPECT_EQ(gyro::dominant_term(terms, 1e4), NoiseTerm::rate_random_walk);
  EXPECT_EQ(gyro::dominant_term(terms, 1e7), NoiseTerm::rate_ramp);
  for (std::size_t i = 1; i < c.points.size(); ++i)
    EXPECT_LE(static_cast<int>(c.points[i].noise), static_cast<int>(c.points[i - 1].noise)) << "point " << i;
  // At the crossing of two terms the larger contribution wins.
  EXPECT_EQ(gyro::dominant_term(terms, 2.9e-4), NoiseTerm::quantization);
  EXPECT_EQ(gyro::dominant_term(terms, 3.1e-4), NoiseTerm::angle_random_walk);
  // A term the fit did not resolve (0) never claims a tau.
  NoiseTerms no_b = terms;
  no_b.bias_instability_dps = 0;
  EXPECT_EQ(gyro::dominant_term(terms, 100), NoiseTerm::bias_instability);
  EXPECT_EQ(gyro::dominant_term(no_b, 100), NoiseTerm::angle_random_walk);
  EXPECT_FALSE(gyro::dominant_term(terms, 0.0));
  EXPECT_FALSE(gyro::dominant_term(NoiseTerms{}, 1.0));
}

TEST(AllanNoiseFromFit, EdfAndIntervalAreAllansOwnForTheTypeOverEverySegment) {
  // Setup: a white-plus-walk rate series split by two NaN into three
  // segments of unequal length; the curve allan_from_rate types by slope,
  // and one curve per fixed type (auto_noise off) as the reference.
  std::vector<double> rate = gyro::testdata::rate_series(60000, 11, 0.05, 2e-4);
  rate[9000] = std::numeric_limits<double>::quiet_NaN();
  rate[31000] = std::numeric_limits<double>::quiet_NaN();
  gyro::AllanOptions opt;
  opt.confidence = 0.9;
  auto curve = gyro::allan_from_rate(rate, 0.01, opt);
  ASSERT_TRUE(curve);
  ASSERT_EQ(curve->segment_points.size(), 3u);
  EXPECT_EQ(curve->confidence, 0.9);
  NoiseTerms terms;
  terms.quantization_deg = 2e-3;            // dominant up to 0.48 s
  terms.angle_random_walk_dps_rthz = 5e-3;  // to 14 s
  terms.bias_instability_dps = 2e-3;        // to 33 s
  terms.rate_random_walk_dps_rts = 4e-4;    // beyond
  // Act.
  ASSERT_TRUE(gyro::set_noise_from_fit(*curve, terms));
  // Check: every point's EDF is allan_edf's for its type summed over the
  // segments, and EDF and interval are those of the curve computed with
  // that type throughout; all four types occur.
  std::vector<PowerLawNoise> seen;
  for (const PowerLawNoise type : {PowerLawNoise::white_phase, PowerLawNoise::white_rate,
                                   PowerLawNoise::flicker_rate, PowerLawNoise::random_walk_rate}) {
    gyro::AllanOptions fixed = opt;
    fixed.auto_noise = false;
    fixed.noise = type;
    auto ref = gyro::allan_from_rate(rate, 0.01, fixed);
    ASSERT_TRUE(ref);
    ASSERT_EQ(ref->points.size(), curve->points.size());
    for (std::size_t i = 0; i < curve->points.size(); ++i) {
      const gyro::AllanPoint& p = curve->points[i];
      if (p.noise != type) continue;
      if (seen.empty() || seen.back() != type) seen.push_back(type);
      double edf = 0;
      for (const std::size_t n : curve->segment_points) edf += gyro::allan_edf(n, p.m, type);
      EXPECT_DOUBLE_EQ(p.edf, edf) << "tau " << p.tau_s;
      EXPECT_DOUBLE_EQ(p.edf, ref->points[i].edf) << "tau " << p.tau_s;
      EXPECT_DOUBLE_EQ(p.ci_low_dps, ref->points[i].ci_low_dps) << "tau " << p.tau_s;
      EXPECT_DOUBLE_EQ(p.ci_high_dps, ref->points[i].ci_high_dps) << "tau " << p.tau_s;
    }
  }
  EXPECT_EQ(seen.size(), 4u);
}

using gyro_test::model_stream;

TEST(AllanNoiseFromFit, TheFlatFilteredShortEndIsWhiteRateNotFlicker) {
  // Setup: the rig's default sensor behind the firmware's 98 Hz DLPF read
  // every 1 ms for 120 s (the recording), two seeds: below the
  // filter's bend the curve is flat, and its slope types those taus flicker
  // rate. With seed 3 the fit above the bend also resolves a small
  // quantisation term, which extrapolated below 16 ms would claim the flat
  // taus as white phase.
  const double bend = gyro::filter_bend_tau_s(gyro::dlpf_bandwidth_hz(2));
  bool quantization_seen = false;
  for (const std::uint64_t seed : {3u, 7u}) {
    const auto rate = model_stream(2, 0.001, 120.0, seed);
    auto curve = gyro::allan_from_rate(rate, 0.001);
    ASSERT_TRUE(curve);
    std::size_t flicker_by_slope = 0;
    for (const gyro::AllanPoint& p : curve->points)
      if (p.tau_s < bend && p.noise == PowerLawNoise::flicker_rate) ++flicker_by_slope;
    EXPECT_GT(flicker_by_slope, 0u) << "the slope no longer misreads the flat end (the test's premise)";
    gyro::NoiseFitOptions fit_opt;
    fit_opt.tau_min_s = bend;
    fit_opt.leading_terms_only = false;  // keep the small quantisation term that leads nowhere
    auto fit = gyro::fit_noise_terms(curve->points, fit_opt);
    ASSERT_TRUE(fit);
    quantization_seen = quantization_seen || fit->terms.quantization_deg > 0.0;
    // Act.
    ASSERT_TRUE(gyro::set_noise_from_fit(*curve, fit->terms, fit_opt));
    // Check: every tau below the bend (outside the fit window) is white
    // rate, the angle random walk dominating the model at the window's
    // start, with white rate's EDF.
    std::size_t below = 0;
    for (const gyro::AllanPoint& p : curve->points) {
      if (p.tau_s >= bend) break;
      ++below;
      EXPECT_EQ(p.noise, PowerLawNoise::white_rate) << "seed " << seed << ", tau " << p.tau_s;
      EXPECT_DOUBLE_EQ(p.edf, gyro::allan_edf(curve->segment_points[0], p.m, PowerLawNoise::white_rate));
      EXPECT_LT(p.ci_low_dps, p.adev_dps);
      EXPECT_GT(p.ci_high_dps, p.adev_dps);
    }
    EXPECT_GT(below, 10u);
  }
  EXPECT_TRUE(quantization_seen) << "no seed resolves quantisation above the bend (the test's premise)";
}

TEST(AllanNoiseFromFit, OutsideTheFitWindowTheNearestFittedTausTypeHolds) {
  // Setup: the model curve of five terms, fitted (say) over 0.01 .. 1000 s
  // only: quantisation dominates the model below 3e-4 s, the rate random
  // walk above 1.19e3 s, both outside the window.
  const NoiseTerms terms = separated_terms();
  gyro::AllanCurve whole = model_curve(terms, std::size_t{1} << 40);
  gyro::AllanCurve windowed = whole;
  gyro::NoiseFitOptions window;
  window.tau_min_s = 0.01;
  window.tau_max_s = 1000;
  // Act.
  ASSERT_TRUE(gyro::set_noise_from_fit(whole, terms));
  ASSERT_TRUE(gyro::set_noise_from_fit(windowed, terms, window));
  // Check: without a window the model's own type everywhere; with it,
  // below the window the angle random walk's (the type at its first tau),
  // above it the bias instability's (at its last), inside the model's.
  for (std::size_t i = 0; i < whole.points.size(); ++i) {
    const double tau = whole.points[i].tau_s;
    const PowerLawNoise want = tau < window.tau_min_s   ? PowerLawNoise::white_rate
                               : tau > window.tau_max_s ? PowerLawNoise::flicker_rate
                                                        : whole.points[i].noise;
    EXPECT_EQ(windowed.points[i].noise, want) << "tau " << tau;
    EXPECT_DOUBLE_EQ(windowed.points[i].edf, gyro::allan_edf(std::size_t{1} << 40, whole.points[i].m, want));
  }
  EXPECT_EQ(whole.points.front().noise, PowerLawNoise::white_phase);
  EXPECT_EQ(whole.points.back().noise, PowerLawNoise::random_walk_rate);
}

TEST(AllanNoiseFromFit, BadInputFailsAndLeavesTheCurveAlone) {
  const NoiseTerms terms = separated_terms();
  const gyro::AllanCurve good = model_curve(terms, 1000000);
  auto same = [](const gyro::AllanCurve& a, const gyro::AllanCurve& b) {
    for (std::size_t i = 0; i < a.points.size(); ++i)
      if (a.points[i].noise != b.points[i].noise || a.points[i].edf != b.points[i].edf) return false;
    return true;
  };
  gyro::AllanCurve c = good;
  c.segment_points.clear();
  auto r = gyro::set_noise_from_fit(c, terms);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::invalid_argument);
  EXPECT_NE(r.error().message.find("allan_from_rate"), std::string::npos) << r.error().message;
  c = good;
  c.confidence = 1.0;
  EXPECT_FALSE(gyro::set_noise_from_fit(c, terms));
  c = good;
  EXPECT_FALSE(gyro::set_noise_from_fit(c, NoiseTerms{}));
  NoiseTerms neg = terms;
  neg.bias_instability_dps = -1e-3;
  EXPECT_FALSE(gyro::set_noise_from_fit(c, neg));
  neg.bias_instability_dps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(gyro::set_noise_from_fit(c, neg));
  gyro::NoiseFitOptions empty_window;
  empty_window.tau_min_s = 2.1e-4;
  empty_window.tau_max_s = 2.9e-4;  // between the taus 2e-4 and 3e-4 s
  r = gyro::set_noise_from_fit(c, terms, empty_window);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("window"), std::string::npos) << r.error().message;
  EXPECT_TRUE(same(c, good));
}

}  // namespace
