// fit, 1e8 points: StreamingLineFit against a closed-form exact reference
// (the other fit tests are in tests/unit/test_fit.cpp; this one is a binary
// of its own, labelled "slow", because it takes several seconds in a
// Debug+ASan build).
#include "gyro/fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace {

using gyro::LinearFit;

/// |actual - expected| <= rel * |expected|, with a message.
::testing::AssertionResult near_rel(const char* what, double actual, long double expected, double rel) {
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

LinearFit must(const gyro::Result<LinearFit>& r) {
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : LinearFit{NAN, NAN, NAN, 0};
}

TEST(FitLarge, HundredMillionStreamedPointsMatchClosedForm) {
  // setup: 1e8 points 15 ms apart (t up to 1.5e6 s), paper-like line
  // y = 0.0366 + 0.0198 t with +-0.07 deg alternating noise. The doubles fed
  // to the fit are the exact values rounded once (relative 1e-16), far below
  // the 1e-9 checked here.
  const AlternatingLine line{0.0L, 0.015L, 0.0366L, 0.0198L, 0.07L, 100'000'000};
  const auto exact = line.exact();
  // act
  gyro::StreamingLineFit s;
  for (std::uint64_t i = 0; i < line.n; ++i) {
    const double ti = 0.015 * static_cast<double>(i);
    s.add(ti, 0.0366 + 0.0198 * ti + ((i & 1u) ? -0.07 : 0.07));
  }
  const LinearFit f = must(s.result());
  // check
  EXPECT_TRUE(near_rel("slope", f.slope, exact.slope, 1e-9));
  EXPECT_TRUE(near_rel("intercept", f.intercept, exact.intercept, 1e-9));
  EXPECT_TRUE(near_rel("r2", f.r2, exact.r2, 1e-9));
  EXPECT_EQ(f.points, line.n);
}

}  // namespace
