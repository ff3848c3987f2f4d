// test_allan.cpp: the Allan deviation against allantools and scipy (fixtures
// from tests/fixtures/allan/make_reference.py), against the statistics of
// generated noise with known parameters, and its handling of gaps and NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "allan_testdata.h"
#include "gyro/allan.h"
#include "gyro/noise_terms.h"
#include "reference_csv.h"

namespace {

using gyro::AllanCurve;
using gyro::AllanOptions;
using gyro::PowerLawNoise;

using gyro::testdata::read_reference_csv;

AllanOptions white_rate_ci() {
  AllanOptions o;
  o.auto_noise = false;
  o.noise = PowerLawNoise::white_rate;
  return o;
}

void expect_matches_reference(const AllanCurve& curve, const std::string& case_name) {
  std::size_t matched = 0;
  std::size_t expected = 0;
  for (const auto& row : read_reference_csv("adev_reference.csv")) {
    if (row[0] != case_name) continue;
    ++expected;
    const auto m = std::stoull(row[2]);
    for (const auto& p : curve.points) {
      if (p.m != m) continue;
      ++matched;
      EXPECT_NEAR(p.tau_s, std::stod(row[3]), 1e-12) << case_name << " m=" << m;
      EXPECT_NEAR(p.adev_dps / std::stod(row[4]), 1.0, 1e-9) << case_name << " m=" << m;
      EXPECT_EQ(p.terms, std::stoull(row[5])) << case_name << " m=" << m;
      EXPECT_NEAR(p.edf / std::stod(row[6]), 1.0, 1e-12) << case_name << " m=" << m;
      EXPECT_NEAR(p.ci_low_dps / std::stod(row[7]), 1.0, 1e-8) << case_name << " m=" << m;
      EXPECT_NEAR(p.ci_high_dps / std::stod(row[8]), 1.0, 1e-8) << case_name << " m=" << m;
    }
  }
  EXPECT_GT(expected, 50u);
  EXPECT_EQ(matched, expected) << "every reference tau must be computed, and no other";
  EXPECT_EQ(curve.points.size(), expected);
}

TEST(Allan, RateSeriesMatchesAllantoolsOadevFreq) {
  const auto rate = gyro::testdata::rate_series(20000, 42, 0.07, 2e-4);
  auto curve = gyro::allan_from_rate(rate, 0.005, white_rate_ci());
  ASSERT_TRUE(curve) << curve.error().message;
  EXPECT_EQ(curve->segments, 1u);
  EXPECT_FALSE(curve->split());
  expect_matches_reference(*curve, "rate");
}

TEST(Allan, AngleSeriesMatchesAllantoolsOadevPhase) {
  const auto angle = gyro::testdata::angle_series(20000, 7, 1e-3, 0.005 / std::sqrt(0.005), 0.005);
  auto curve = gyro::allan_from_angle(angle, 0.005, white_rate_ci());
  ASSERT_TRUE(curve) << curve.error().message;
  expect_matches_reference(*curve, "angle");
}

/// The overlapping ADEV of a rate series by the textbook formula, in long
/// double: integrate (mean removed, x_0 = 0), then sum the squared second
/// differences of each m directly. The reference for series long enough to
/// cross the implementation's pieces (16384) and chunks (262144 points).
std::vector<long double> direct_oadev(const std::vector<double>& rate, double tau0,
                                      const std::vector<std::uint64_t>& ms) {
  long double mean = 0;
  for (double r : rate) mean += r;
  mean /= static_cast<long double>(rate.size());
  std::vector<long double> x(rate.size() + 1, 0.0L);
  for (std::size_t k = 0; k < rate.size(); ++k) x[k + 1] = x[k] + (rate[k] - mean) * tau0;
  std::vector<long double> out;
  for (std::uint64_t m : ms) {
    long double sum = 0;
    const std::size_t terms = x.size() - 2 * m;
    for (std::size_t i = 0; i < terms; ++i) {
      const long double d = x[i + 2 * m] - 2 * x[i + m] + x[i];
      sum += d * d;
    }
    const long double tau = static_cast<long double>(m) * tau0;
    out.push_back(std::sqrt(sum / (2.0L * static_cast<long double>(terms))) / tau);
  }
  return out;
}

/// A flicker-like rate (bias instability): 1.1 deg/s plus five AR(1)
/// processes whose time constants are a decade apart and whose variances are
/// equal, a sum whose PSD is close to 1/f over those decades, plus white.
std::vector<double> flicker_like_series(std::size_t n, std::uint64_t seed) {
  gyro::testdata::SplitMix g(seed);
  double state[5] = {0, 0, 0, 0, 0};
  std::vector<double> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    double v = 1.1 + 0.01 * g.normal();
    double tc = 3.0;
    for (double& s : state) {
      const double a = std::exp(-1.0 / tc);
      s = a * s + std::sqrt(1.0 - a * a) * 0.02 * g.normal();
      v += s;
      tc *= 10.0;
    }
    out.push_back(v);
  }
  return out;
}

/// allan_from_rate (const input, straight from the rate) against the phase
/// kernel of allan_from_rate_in_place on a copy: the same taus, terms, noise
/// types and EDF, the deviations and intervals equal to rounding.
void expect_const_matches_in_place(const std::vector<double>& rate, const AllanOptions& o,
                                   const std::string& what) {
  auto direct = gyro::allan_from_rate(rate, 0.005, o);
  auto copy = rate;
  auto phase = gyro::allan_from_rate_in_place(copy, 0.005, o);
  ASSERT_TRUE(direct && phase) << what;
  EXPECT_EQ(direct->segments, phase->segments) << what;
  EXPECT_EQ(direct->samples_used, phase->samples_used) << what;
  EXPECT_EQ(direct->non_finite, phase->non_finite) << what;
  EXPECT_EQ(direct->notes, phase->notes) << what;
  ASSERT_EQ(direct->points.size(), phase->points.size()) << what;
  ASSERT_GT(direct->points.size(), 10u) << what;
  for (std::size_t i = 0; i < phase->points.size(); ++i) {
    const auto& d = direct->points[i];
    const auto& p = phase->points[i];
    EXPECT_EQ(d.m, p.m) << what;
    EXPECT_EQ(d.tau_s, p.tau_s) << what;
    EXPECT_EQ(d.terms, p.terms) << what << " m=" << p.m;
    EXPECT_EQ(d.noise, p.noise) << what << " m=" << p.m;
    EXPECT_EQ(d.edf, p.edf) << what << " m=" << p.m;
    EXPECT_NEAR(d.adev_dps / p.adev_dps, 1.0, 1e-9) << what << " m=" << p.m;
    EXPECT_NEAR(d.ci_low_dps / p.ci_low_dps, 1.0, 1e-9) << what << " m=" << p.m;
    EXPECT_NEAR(d.ci_high_dps / p.ci_high_dps, 1.0, 1e-9) << what << " m=" << p.m;
  }
}

TEST(Allan, ConstRateAgreesWithThePhaseKernel) {
  AllanOptions all;
  all.spacing = gyro::TauSpacing::all;  // every m, including those between the kernels' block sizes
  AllanOptions decade;                  // 20 per decade, noise types identified from the curve
  expect_const_matches_in_place(gyro::testdata::rate_series(3000, 3, 0.07, 0.0), all, "white, every m");
  expect_const_matches_in_place(gyro::testdata::rate_series(50000, 4, 0.07, 0.0), decade, "white");
  expect_const_matches_in_place(gyro::testdata::rate_series(50000, 5, 0.0, 1e-3), decade, "random walk");
  expect_const_matches_in_place(gyro::testdata::rate_series(50000, 6, 0.07, 1e-4), decade, "white + walk");
  expect_const_matches_in_place(flicker_like_series(50000, 7), decade, "flicker-like");
  auto offset = gyro::testdata::rate_series(50000, 8, 0.01, 0.0);
  for (double& v : offset) v += 20.0;
  expect_const_matches_in_place(offset, decade, "white on 20 deg/s");
  // Segments (NaN) of lengths that leave partial blocks and checkpoints.
  auto split = gyro::testdata::rate_series(40000, 9, 0.07, 1e-4);
  split[3] = std::numeric_limits<double>::quiet_NaN();
  split[12345] = std::numeric_limits<double>::infinity();
  split[12346] = std::numeric_limits<double>::quiet_NaN();
  expect_const_matches_in_place(split, decade, "split at NaN");
}

TEST(Allan, ConstRateKeepsALargeOffsetOutOfTheSums) {
  // On 250 deg/s the phase kernel's angle is ~10^4 times its second
  // differences and it loses ~1e-9; straight from the rate, neighbours are
  // subtracted first and the offset cancels exactly.
  auto rate = gyro::testdata::rate_series(50000, 8, 0.01, 0.0);
  for (double& v : rate) v += 250.0;
  auto curve = gyro::allan_from_rate(rate, 0.005);
  ASSERT_TRUE(curve) << curve.error().message;
  std::vector<std::uint64_t> ms;
  for (const auto& p : curve->points) ms.push_back(p.m);
  const auto ref = direct_oadev(rate, 0.005, ms);
  for (std::size_t i = 0; i < ms.size(); ++i)
    EXPECT_NEAR(curve->points[i].adev_dps / static_cast<double>(ref[i]), 1.0, 1e-13) << "m=" << ms[i];
}

TEST(Allan, ConstRateAgreesWithThePhaseKernelOnLongSeries) {
  // Several work chunks (131072 terms) and m with 2m across them.
  AllanOptions octave;
  octave.spacing = gyro::TauSpacing::octave;
  expect_const_matches_in_place(gyro::testdata::rate_series(300001, 10, 0.07, 1e-4), octave, "long");
  expect_const_matches_in_place(flicker_like_series(300001, 11), octave, "long flicker-like");
}

// 5 groups of 4 pieces, a partial group, two chunks, and taus whose 2m
// reaches across chunks.
constexpr std::size_t kLongSeries = 20 * 16384 + 777;

TEST(Allan, LongRateSeriesMatchesTheDirectSum) {
  const auto rate = gyro::testdata::rate_series(kLongSeries, 11, 0.07, 1e-4);
  AllanOptions o;
  o.spacing = gyro::TauSpacing::octave;
  auto curve = gyro::allan_from_rate(rate, 0.005, o);
  ASSERT_TRUE(curve) << curve.error().message;
  std::vector<std::uint64_t> ms;
  for (const auto& p : curve->points) ms.push_back(p.m);
  ASSERT_GE(ms.size(), 17u);
  EXPECT_EQ(ms.back(), 65536u);
  const auto ref = direct_oadev(rate, 0.005, ms);
  for (std::size_t i = 0; i < ms.size(); ++i)
    EXPECT_NEAR(curve->points[i].adev_dps / static_cast<double>(ref[i]), 1.0, 1e-9) << "m=" << ms[i];
}

TEST(Allan, ThreadCountDoesNotChangeTheCurve) {
  auto rate = gyro::testdata::rate_series(kLongSeries, 12, 0.07, 1e-4);
  auto with_nan = rate;
  with_nan[kLongSeries / 3] = std::numeric_limits<double>::quiet_NaN();  // the segmented path
  std::vector<double> angle(rate.size());
  double sum = 0;
  for (std::size_t k = 0; k < rate.size(); ++k) angle[k] = (sum += rate[k]) * 0.005;
  auto run = [](auto compute) {
    std::vector<std::vector<double>> curves;
    for (unsigned threads : {1u, 2u, 3u, 8u}) {
      AllanOptions o;
      o.threads = threads;
      auto c = compute(o);
      EXPECT_TRUE(c) << c.error().message;
      if (!c) return;
      std::vector<double> adev;
      for (const auto& p : c->points) adev.push_back(p.adev_dps);
      curves.push_back(adev);
    }
    ASSERT_GT(curves[0].size(), 80u);
    for (std::size_t k = 1; k < curves.size(); ++k) EXPECT_EQ(curves[k], curves[0]) << "thread set " << k;
  };
  run([&](const AllanOptions& o) { return gyro::allan_from_rate(rate, 0.005, o); });
  run([&](const AllanOptions& o) { return gyro::allan_from_rate(with_nan, 0.005, o); });
  run([&](const AllanOptions& o) {  // its segments integrated on the threads
    auto copy = with_nan;
    return gyro::allan_from_rate_in_place(copy, 0.005, o);
  });
  run([&](const AllanOptions& o) { return gyro::allan_from_angle(angle, 0.005, o); });
}

TEST(Allan, NanInTheLastPieceSplitsTheLongSeries) {
  auto rate = gyro::testdata::rate_series(kLongSeries, 13, 0.07, 0.0);
  rate.back() = std::numeric_limits<double>::infinity();
  auto curve = gyro::allan_from_rate(rate, 0.005);
  ASSERT_TRUE(curve) << curve.error().message;
  EXPECT_EQ(curve->non_finite, 1u);
  EXPECT_EQ(curve->samples_used, kLongSeries - 1);
  for (const auto& p : curve->points) EXPECT_TRUE(std::isfinite(p.adev_dps)) << "m=" << p.m;
}

TEST(Allan, EdfMatchesAllantoolsEdfSimple) {
  const auto rows = read_reference_csv("edf_reference.csv");
  ASSERT_EQ(rows.size(), 30u);
  for (const auto& row : rows) {
    const auto n = std::stoull(row[0]);
    const auto m = std::stoull(row[1]);
    const auto alpha = static_cast<PowerLawNoise>(std::stoi(row[2]));
    // m = 1 of flicker and random-walk rate noise takes Greenhall's exact
    // sum (test_allan_edf_m1.cpp).
    if (m == 1 && std::stoi(row[2]) < 0) continue;
    EXPECT_NEAR(gyro::allan_edf(n, m, alpha) / std::stod(row[3]), 1.0, 1e-12)
        << "n=" << n << " m=" << m << " alpha=" << row[2];
  }
}

TEST(Allan, WhiteRateNoiseRecoversItsDensity) {
  // White rate noise of density N: sd N / sqrt(tau0) per sample, and
  // sigma(tau) = N / sqrt(tau).
  const double tau0 = 0.005, density = 0.005;
  auto rate = gyro::testdata::rate_series(200000, 11, density / std::sqrt(tau0), 0.0);
  auto curve = gyro::allan_from_rate(rate, tau0);
  ASSERT_TRUE(curve);
  for (const auto& p : curve->points) {
    if (p.tau_s > 5.0) break;  // keep to taus with tight intervals
    EXPECT_NEAR(p.adev_dps * std::sqrt(p.tau_s) / density, 1.0, 0.10) << "tau " << p.tau_s;
    EXPECT_EQ(p.noise, PowerLawNoise::white_rate) << "tau " << p.tau_s;
  }
}

TEST(Allan, RateRandomWalkRecoversK) {
  // Rate random walk K: increments K sqrt(tau0) per sample, sigma(tau) = K sqrt(tau / 3).
  const double tau0 = 0.01, k = 1e-3;
  auto rate = gyro::testdata::rate_series(400000, 5, 0.0, k * std::sqrt(tau0));
  auto curve = gyro::allan_from_rate(rate, tau0);
  ASSERT_TRUE(curve);
  int checked = 0;
  for (const auto& p : curve->points) {
    if (p.tau_s < 0.5 || p.tau_s > 20.0) continue;
    ++checked;
    EXPECT_NEAR(p.adev_dps / (k * std::sqrt(p.tau_s / 3.0)), 1.0, 0.10) << "tau " << p.tau_s;
    EXPECT_EQ(p.noise, PowerLawNoise::random_walk_rate) << "tau " << p.tau_s;
  }
  EXPECT_GT(checked, 20);
}

TEST(Allan, AutoNoiseTypeKeepsTheFitOnWhiteRateRecords) {
  // Setup: ten seeded white-rate records (N = 0.005 deg/s/sqrt(Hz), 500 s at
  // 200 Hz). Their last few taus are noisy; read as white phase, those points
  // get an EDF near the sample count and drag the five-term fit (several of
  // these seeds gave N 17 % low that way).
  const double tau0 = 0.005, density = 0.005;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto rate = gyro::testdata::rate_series(100000, seed, density / std::sqrt(tau0), 0.0);
    // Act: the noise type identified per tau (the default), all five terms fitted.
    auto curve = gyro::allan_from_rate(rate, tau0);
    ASSERT_TRUE(curve) << curve.error().message;
    auto fit = gyro::fit_noise_terms(curve->points);
    ASSERT_TRUE(fit) << fit.error().message;
    // Check
    EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / density, 1.0, 0.10) << "seed " << seed;
    for (const auto& p : curve->points)
      EXPECT_NE(p.noise, PowerLawNoise::white_phase) << "seed " << seed << " tau " << p.tau_s;
  }
}

TEST(Allan, AutoNoiseTypeSeesWhitePhaseOnlyAtTheShortEnd) {
  // Setup: white angle noise Q = 2e-3 deg on white rate noise N = 0.005
  // deg/s/sqrt(Hz): sigma^2 = 3 Q^2 / tau^2 + N^2 / tau, slope -1 below
  // tau = 3 Q^2 / N^2 = 0.48 s, -1/2 above.
  const double tau0 = 0.005, density = 0.005, q = 2e-3;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto angle = gyro::testdata::angle_series(200000, seed, q, density / std::sqrt(tau0), tau0);
    // Act
    auto curve = gyro::allan_from_angle(angle, tau0);
    ASSERT_TRUE(curve) << curve.error().message;
    gyro::NoiseFitOptions o;
    o.fit = {true, true, false, false, false};
    auto fit = gyro::fit_noise_terms(curve->points, o);
    ASSERT_TRUE(fit) << fit.error().message;
    // Check: white phase well below the corner, white rate well above it,
    // and never white phase again once another type has shown.
    bool past_phase = false;
    for (const auto& p : curve->points) {
      if (p.tau_s < 0.1) {
        EXPECT_EQ(p.noise, PowerLawNoise::white_phase) << "seed " << seed << " tau " << p.tau_s;
      }
      if (p.tau_s > 2.0 && p.tau_s < 50.0) {
        EXPECT_EQ(p.noise, PowerLawNoise::white_rate) << "seed " << seed << " tau " << p.tau_s;
      }
      if (past_phase) {
        EXPECT_NE(p.noise, PowerLawNoise::white_phase) << "seed " << seed << " tau " << p.tau_s;
      }
      past_phase = past_phase || p.noise != PowerLawNoise::white_phase;
    }
    EXPECT_NEAR(fit->terms.quantization_deg / q, 1.0, 0.10) << "seed " << seed;
    EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / density, 1.0, 0.10) << "seed " << seed;
  }
}

TEST(Allan, ConfidenceIntervalsCoverAtTheirLevel) {
  // 300 independent white-noise series: the one-sigma interval at m = 16
  // must contain the true sigma = s / sqrt(m) in about 68 % of them.
  const double s = 1.0;
  const std::uint64_t m = 16;
  int covered = 0;
  const int trials = 300;
  for (int t = 0; t < trials; ++t) {
    auto rate = gyro::testdata::rate_series(1000, 100 + static_cast<std::uint64_t>(t), s, 0.0);
    auto curve = gyro::allan_from_rate(rate, 1.0, white_rate_ci());
    ASSERT_TRUE(curve);
    for (const auto& p : curve->points)
      if (p.m == m) covered += (p.ci_low_dps <= s / 4.0 && s / 4.0 <= p.ci_high_dps) ? 1 : 0;
  }
  const double frac = covered / static_cast<double>(trials);
  EXPECT_NEAR(frac, 0.683, 0.08) << covered << " of " << trials;
}

TEST(Allan, NanSplitsAndPoolsInsteadOfPoisoning) {
  auto rate = gyro::testdata::rate_series(6000, 9, 0.07, 0.0);
  std::vector<double> a(rate.begin(), rate.begin() + 3000);
  std::vector<double> b(rate.begin() + 3001, rate.end());
  rate[3000] = std::numeric_limits<double>::quiet_NaN();
  AllanOptions o;
  o.spacing = gyro::TauSpacing::octave;
  auto whole = gyro::allan_from_rate(rate, 0.005, o);
  auto ca = gyro::allan_from_rate(a, 0.005, o);
  auto cb = gyro::allan_from_rate(b, 0.005, o);
  ASSERT_TRUE(whole && ca && cb);
  EXPECT_EQ(whole->segments, 2u);
  EXPECT_EQ(whole->non_finite, 1u);
  EXPECT_TRUE(whole->split());
  ASSERT_FALSE(whole->notes.empty());
  EXPECT_NE(whole->notes[0].find("2 segment"), std::string::npos) << whole->notes[0];
  for (const auto& p : whole->points) {
    ASSERT_TRUE(std::isfinite(p.adev_dps) && std::isfinite(p.ci_low_dps) && std::isfinite(p.ci_high_dps));
    // Pooled: sigma^2 * terms adds over the segments.
    double num = 0, den = 0;
    for (const auto* c : {&*ca, &*cb})
      for (const auto& q : c->points)
        if (q.m == p.m) {
          num += q.adev_dps * q.adev_dps * static_cast<double>(q.terms);
          den += static_cast<double>(q.terms);
        }
    EXPECT_EQ(static_cast<double>(p.terms), den);
    EXPECT_NEAR(p.adev_dps, std::sqrt(num / den), 1e-12 * p.adev_dps) << "m=" << p.m;
  }
}

TEST(Allan, NonFiniteValuesAtPieceEdgesSplitTheRateWhereTheyAre) {
  // The split scans pieces of 16384 values side by side: NaN and inf at the
  // first value, on both sides of a piece edge, next to each other and at the
  // last value give the segments between them, on any thread count.
  constexpr std::size_t kPiece = 16384;
  auto rate = gyro::testdata::rate_series(3 * kPiece + 100, 21, 0.07, 0.0);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (const std::size_t i : {std::size_t{0}, kPiece - 1, kPiece, kPiece + 1, rate.size() - 1})
    rate[i] = kNaN;
  rate[40000] = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<double>> parts{{rate.begin() + 1, rate.begin() + kPiece - 1},
                                               {rate.begin() + kPiece + 2, rate.begin() + 40000},
                                               {rate.begin() + 40001, rate.end() - 1}};
  AllanOptions o;
  o.spacing = gyro::TauSpacing::octave;
  std::vector<double> first;
  for (const unsigned threads : {1u, 2u, 3u}) {
    o.threads = threads;
    auto copy = rate;
    auto whole = gyro::allan_from_rate_in_place(copy, 0.005, o);
    ASSERT_TRUE(whole) << whole.error().message;
    EXPECT_EQ(whole->non_finite, 6u);
    EXPECT_EQ(whole->segments, 3u);
    std::vector<double> adev;
    for (const auto& p : whole->points) adev.push_back(p.adev_dps);
    if (first.empty()) first = adev;
    EXPECT_EQ(adev, first) << threads << " threads";
    for (const auto& p : whole->points) {
      double num = 0, den = 0;  // pooled: sigma^2 * terms adds over the segments
      std::size_t found = 0;    // a short part's own curve stops at a smaller m
      for (const auto& part : parts) {
        auto c = gyro::allan_from_rate(part, 0.005, o);
        ASSERT_TRUE(c) << c.error().message;
        for (const auto& q : c->points)
          if (q.m == p.m) {
            num += q.adev_dps * q.adev_dps * static_cast<double>(q.terms);
            den += static_cast<double>(q.terms);
            ++found;
          }
      }
      if (found < parts.size()) continue;
      EXPECT_EQ(static_cast<double>(p.terms), den) << "m=" << p.m;
      EXPECT_NEAR(p.adev_dps, std::sqrt(num / den), 1e-12 * p.adev_dps) << "m=" << p.m;
    }
  }
}

TEST(Allan, TimedAngleSplitsAtGapsAndTakesTheMedianStep) {
  auto angle = gyro::testdata::angle_series(4000, 21, 0.0, 0.07, 0.015);
  std::vector<double> t(angle.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.015 * static_cast<double>(i) + (i >= 2000 ? 3.0 : 0.0);
  t[100] += 0.002;  // jitter inside the band is not a gap
  auto curve = gyro::allan_from_timed_angle(t, angle);
  ASSERT_TRUE(curve) << curve.error().message;
  EXPECT_NEAR(curve->tau0_s, 0.015, 1e-12);
  EXPECT_EQ(curve->time_gaps, 1u);
  EXPECT_EQ(curve->segments, 2u);
  // Same as the two halves pooled through NaN splitting of an angle series.
  std::vector<double> split(angle);
  split.insert(split.begin() + 2000, std::numeric_limits<double>::quiet_NaN());
  auto ref = gyro::allan_from_angle(split, 0.015);
  ASSERT_TRUE(ref);
  ASSERT_EQ(ref->points.size(), curve->points.size());
  // (tau0 here is the median of rounded steps, 0.015 to ~1e-15.)
  for (std::size_t i = 0; i < ref->points.size(); ++i)
    EXPECT_NEAR(curve->points[i].adev_dps / ref->points[i].adev_dps, 1.0, 1e-9);
}

TEST(Allan, FactorsFollowTheSpacing) {
  AllanOptions o;
  o.spacing = gyro::TauSpacing::octave;
  EXPECT_EQ(gyro::allan_factors(1001, o), (std::vector<std::uint64_t>{1, 2, 4, 8, 16, 32, 64, 128}));
  o.spacing = gyro::TauSpacing::per_decade;
  o.per_decade = 3;
  EXPECT_EQ(gyro::allan_factors(1001, o), (std::vector<std::uint64_t>{1, 2, 5, 10, 22, 46, 100, 215}));
  EXPECT_TRUE(gyro::allan_factors(2, o).empty());
}

TEST(Allan, FailuresAreErrorsNotNumbers) {
  std::vector<double> nan3(3, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(gyro::allan_from_rate(nan3, 0.01).error().code, gyro::Errc::too_few_points);
  EXPECT_EQ(gyro::allan_from_rate(std::vector<double>{1.0}, 0.01).error().code, gyro::Errc::too_few_points);
  EXPECT_EQ(gyro::allan_from_angle(std::vector<double>{1.0, 2.0}, 0.01).error().code,
            gyro::Errc::too_few_points);
  std::vector<double> ok(100, 1.0);
  EXPECT_EQ(gyro::allan_from_rate(ok, 0.0).error().code, gyro::Errc::invalid_argument);
  EXPECT_EQ(gyro::allan_from_rate(ok, -1.0).error().code, gyro::Errc::invalid_argument);
  AllanOptions bad;
  bad.confidence = 1.0;
  EXPECT_EQ(gyro::allan_from_rate(ok, 0.01, bad).error().code, gyro::Errc::invalid_argument);
  std::vector<double> t{0.0, 0.1};
  EXPECT_EQ(gyro::allan_from_timed_angle(t, ok).error().code, gyro::Errc::invalid_argument);
}

}  // namespace
