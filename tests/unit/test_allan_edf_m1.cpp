// test_allan_edf_m1.cpp: the EDF of the first point of every curve (m = 1)
// against Greenhall's published algorithm (C. A. Greenhall and W. J. Riley,
// "Uncertainty of stability variances based on finite differences", 2003;
// Greenhall 2004, eqs. 7-10 and 13), written out here on its own for
// discrete phase samples, and against the exact EDF of white rate noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "gyro/allan.h"

namespace {

using gyro::PowerLawNoise;

/// Eq. 7: sw(t) for the noise of rate PSD exponent alpha, discrete phase
/// samples (the F = infinity form, index alpha + 2).
double sw(double t, int alpha) {
  if (alpha == 0) return -std::fabs(t);                                     // white rate
  if (alpha == -1) return t == 0.0 ? 0.0 : t * t * std::log(std::fabs(t));  // flicker rate
  return std::pow(std::fabs(t), 3.0);                                       // random walk rate
}

/// Eq. 9 for the Allan variance (d = 2): the binomial filter 1 -4 6 -4 1.
double sz(double t, int alpha) {
  const double c[5] = {1, -4, 6, -4, 1};
  double z = 0;
  for (int k = 0; k < 5; ++k) z += c[k] * sw(t + k - 2, alpha);
  return z;
}

/// Eqs. 10 and 13: the overlapping ADEV's EDF at m = 1 (S = 1) from n phase
/// points.
double greenhall_m1(std::size_t n, int alpha) {
  const double big_m = static_cast<double>(n) - 2.0;  // 1 + floor(S (N - L) / m), L = 2
  const int j = static_cast<int>(std::min(big_m, 3.0));
  double basic = sz(0, alpha) * sz(0, alpha) + (1.0 - j / big_m) * sz(j, alpha) * sz(j, alpha);
  for (int k = 1; k < j; ++k) basic += 2.0 * (1.0 - k / big_m) * sz(k, alpha) * sz(k, alpha);
  return sz(0, alpha) * sz(0, alpha) * big_m / basic;
}

TEST(AllanEdfM1, TheReferenceGivesTheExactEdfOfWhiteRateNoise) {
  // The first differences of white rate samples have correlation -1/2 at
  // lag 1: 2 E^2 / Var of their mean square is M^2 / (1.5 M - 0.5).
  for (const std::size_t n : {5u, 11u, 101u, 120001u}) {
    const double big_m = static_cast<double>(n) - 2.0;
    EXPECT_NEAR(greenhall_m1(n, 0), big_m * big_m / (1.5 * big_m - 0.5), 1e-9 * big_m) << "n " << n;
  }
}

TEST(AllanEdfM1, AllanEdfAtM1IsGreenhallsForTheRateNoises) {
  for (const std::size_t n : {4u, 11u, 101u, 10001u, 120001u}) {
    for (const auto& [noise, alpha] :
         {std::pair{PowerLawNoise::flicker_rate, -1}, std::pair{PowerLawNoise::random_walk_rate, -2}}) {
      EXPECT_NEAR(gyro::allan_edf(n, 1, noise) / greenhall_m1(n, alpha), 1.0, 1e-12)
          << "n " << n << ", alpha " << alpha;
    }
  }
  // White rate noise keeps Table 5's formula (allantools' edf_simple, the
  // fixtures of test_allan.cpp): within 1e-4 of the exact sum from 10^4
  // points on, 5 % at 11.
  for (const std::size_t n : {10001u, 120001u}) {
    EXPECT_NEAR(gyro::allan_edf(n, 1, PowerLawNoise::white_rate) / greenhall_m1(n, 0), 1.0, 1e-4)
        << "n " << n;
  }
  // Flicker rate noise: NIST SP 1065 Table 5 (allantools' edf_simple) gives
  // 2(N-2)/(2.3N-4.9) at m = 1, below 1 for any N, so that a first point
  // typed flicker had an interval spanning a factor of several; Greenhall
  // gives about 0.88 M.
  EXPECT_GT(gyro::allan_edf(120001, 1, PowerLawNoise::flicker_rate), 0.85 * 120001);
  // From m = 2 on the simple formulas stay (test_allan.cpp's fixture).
  EXPECT_NEAR(gyro::allan_edf(101, 2, PowerLawNoise::flicker_rate), 5.0 * 101 * 101 / (4.0 * 2 * (101 + 6)),
              1e-9);
}

TEST(AllanEdfM1, TheFirstPointsIntervalOfAFlickerCurveIsNarrow) {
  // Setup: a curve whose first point the EDF types as flicker (a flat
  // start): its interval must be a few per cent wide, not a factor.
  std::vector<double> rate(20000);
  for (std::size_t i = 0; i < rate.size(); ++i)
    rate[i] = (i % 2 == 0 ? 1.0 : -1.0) * 0.01 + 1e-3 * std::sin(0.001 * static_cast<double>(i));
  gyro::AllanOptions opt;
  opt.auto_noise = false;
  opt.noise = PowerLawNoise::flicker_rate;
  auto c = gyro::allan_from_rate(rate, 0.001, opt);
  ASSERT_TRUE(c);
  const gyro::AllanPoint& p = c->points.front();
  ASSERT_EQ(p.m, 1u);
  EXPECT_LT(p.ci_high_dps / p.ci_low_dps, 1.05) << p.ci_low_dps << " .. " << p.ci_high_dps;
}

}  // namespace
