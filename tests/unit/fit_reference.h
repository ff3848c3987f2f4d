// Exact references for the least-squares fit tests (tests/unit/test_fit.cpp
// and the 1e8-point tests/report/fit_large.cpp): a relative-error assertion
// and a line with alternating noise whose fit is known in closed form.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace gyro_test {

/// |actual - expected| <= rel * |expected|, with a message.
inline ::testing::AssertionResult near_rel(const char* what, double actual, long double expected, double rel) {
  const long double s = std::fabs(expected);
  const long double err = std::fabs(static_cast<long double>(actual) - expected);
  if (err <= static_cast<long double>(rel) * s) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": got " << actual << ", expected " << static_cast<double>(expected)
                                       << ", relative error " << static_cast<double>(err / s) << " > " << rel;
}

/// The exact fit of y = a + b t + e on t_i = t0 + h i, i = 0..n-1 (n even),
/// with e_i = +d for even i and -d for odd i. In closed form:
///   S_tt = h^2 n (n^2 - 1) / 12,  S_te = -h d n / 2,  S_ee = n d^2
///   slope = b + S_te / S_tt,  intercept = a + b tbar - slope tbar
///   R^2 = (b S_tt + S_te)^2 / (S_tt (b^2 S_tt + 2 b S_te + S_ee))
struct AlternatingLine {
  long double t0, h, a, b, d;
  std::uint64_t n;
  [[nodiscard]] double t(std::uint64_t i) const { return static_cast<double>(t0 + h * static_cast<long double>(i)); }
  [[nodiscard]] double y(std::uint64_t i) const {
    const long double e = (i % 2 == 0) ? d : -d;
    return static_cast<double>(a + b * static_cast<long double>(t(i)) + e);
  }
  struct Exact {
    long double intercept, slope, r2;
  };
  [[nodiscard]] Exact exact() const {
    const long double nn = static_cast<long double>(n);
    const long double s_tt = h * h * nn * (nn * nn - 1.0L) / 12.0L;
    const long double s_te = -h * d * nn / 2.0L;
    const long double s_ee = nn * d * d;
    const long double tbar = t0 + h * (nn - 1.0L) / 2.0L;
    const long double slope = b + s_te / s_tt;
    const long double intercept = a + (b - slope) * tbar;
    const long double s_ty = b * s_tt + s_te;
    const long double s_yy = b * b * s_tt + 2.0L * b * s_te + s_ee;
    return {intercept, slope, s_ty * s_ty / (s_tt * s_yy)};
  }
};

}  // namespace gyro_test
