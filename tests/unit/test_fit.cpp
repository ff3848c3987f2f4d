// fit: ordinary least squares of y on t, batch and streaming, against exact
// references (closed forms with exactly representable data, and long-double
// two-pass sums), including t up to 1e6 s. The 1e8-point check is its own
// binary (tests/report/fit_large.cpp, ctest label "slow"): it takes ~0.3 s
// optimised but several seconds in a Debug+ASan build.
#include "gyro/fit.h"

#include <gtest/gtest.h>

#include "fit_reference.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace {

using gyro::Errc;
using gyro::LinearFit;

using gyro_test::AlternatingLine;
using gyro_test::near_rel;

/// A long-double two-pass reference fit (relative error ~ n * 5e-20).
struct Reference {
  long double intercept, slope, r2, mean_t, mean_y;
};
Reference reference_fit(const std::vector<double>& t, const std::vector<double>& y) {
  long double st = 0, sy = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sy += y[i];
  }
  const long double n = static_cast<long double>(t.size());
  const long double mt = st / n, my = sy / n;
  long double tt = 0, yy = 0, ty = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const long double dt = t[i] - mt, dy = y[i] - my;
    tt += dt * dt;
    yy += dy * dy;
    ty += dt * dy;
  }
  const long double slope = ty / tt;
  return {my - slope * mt, slope, ty * ty / (tt * yy), mt, my};
}

LinearFit must(const gyro::Result<LinearFit>& r) {
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : LinearFit{NAN, NAN, NAN, 0};
}

TEST(Fit, ExactLineIsRecoveredExactly) {
  // setup: y = 2 + 0.5 t, exactly representable
  std::vector<double> t, y;
  for (int i = 0; i < 10; ++i) {
    t.push_back(i);
    y.push_back(2.0 + 0.5 * i);
  }
  // act
  const LinearFit f = must(gyro::fit_line(t, y));
  // check
  EXPECT_DOUBLE_EQ(f.intercept, 2.0);
  EXPECT_DOUBLE_EQ(f.slope, 0.5);
  EXPECT_DOUBLE_EQ(f.r2, 1.0);
  EXPECT_EQ(f.points, 10u);
}

TEST(Fit, ThreePointsByHand) {
  // setup: (0,0), (1,1), (2,3): tbar 1, ybar 4/3, S_tt 2, S_ty 3, S_yy 14/3
  // slope 3/2, intercept 4/3 - 3/2 = -1/6, R^2 = 9 / (2 * 14/3) = 27/28
  const std::vector<double> t{0, 1, 2}, y{0, 1, 3};
  // act
  const LinearFit f = must(gyro::fit_line(t, y));
  // check
  EXPECT_TRUE(near_rel("slope", f.slope, 1.5L, 1e-15));
  EXPECT_TRUE(near_rel("intercept", f.intercept, -1.0L / 6.0L, 1e-15));
  EXPECT_TRUE(near_rel("r2", f.r2, 27.0L / 28.0L, 1e-15));
}

TEST(Fit, AlternatingNoiseAtLargeTimesMatchesClosedForm) {
  // setup: t from 1e6 s, 15.625 ms apart, 4000 points
  const AlternatingLine line{1.0e6L, 1.0L / 64.0L, 0.0625L, 0.01953125L, 0.25L, 4000};
  std::vector<double> t, y;
  for (std::uint64_t i = 0; i < line.n; ++i) {
    t.push_back(line.t(i));
    y.push_back(line.y(i));
  }
  const auto exact = line.exact();
  // act
  const LinearFit batch = must(gyro::fit_line(t, y));
  gyro::StreamingLineFit s;
  for (std::size_t i = 0; i < t.size(); ++i) s.add(t[i], y[i]);
  const LinearFit stream = must(s.result());
  // check (the intercept is extrapolated 1e6 s back: still 1e-9 relative)
  for (const LinearFit* f : {&batch, &stream}) {
    EXPECT_TRUE(near_rel("slope", f->slope, exact.slope, 1e-9));
    EXPECT_TRUE(near_rel("intercept", f->intercept, exact.intercept, 1e-9));
    EXPECT_TRUE(near_rel("r2", f->r2, exact.r2, 1e-9));
    EXPECT_EQ(f->points, 4000u);
  }
}

TEST(Fit, NoisyDataMatchesLongDoubleReference) {
  // setup: a drift-like series with t up to 1e6 s, jittered sampling and
  // Gaussian noise (fixed seed)
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  std::vector<double> t, y;
  for (int i = 0; i < 200000; ++i) {
    const double ti = 1.0e6 - 3000.0 + 0.015 * i + jitter(rng);
    t.push_back(ti);
    y.push_back(0.3 + 0.0033 * (ti - 1.0e6) + noise(rng));
  }
  const Reference ref = reference_fit(t, y);
  // act
  const LinearFit batch = must(gyro::fit_line(t, y));
  gyro::StreamingLineFit s;
  for (std::size_t i = 0; i < t.size(); ++i) s.add(t[i], y[i]);
  const LinearFit stream = must(s.result());
  // check
  for (const LinearFit* f : {&batch, &stream}) {
    EXPECT_TRUE(near_rel("slope", f->slope, ref.slope, 1e-9));
    EXPECT_TRUE(near_rel("intercept", f->intercept, ref.intercept, 1e-9));
    EXPECT_TRUE(near_rel("r2", f->r2, ref.r2, 1e-9));
    EXPECT_GT(f->r2, 0.0);
    EXPECT_LT(f->r2, 1.0);
  }
}

TEST(Fit, StreamingEqualsBatchAcrossBlockBoundaries) {
  // setup: sizes around the streaming block length (256)
  for (int n : {2, 3, 255, 256, 257, 511, 512, 513, 1000, 100000}) {
    std::vector<double> t, y;
    for (int i = 0; i < n; ++i) {
      t.push_back(0.015 * i);
      y.push_back(std::fabs(std::sin(0.37 * i)) + 0.01 * i);
    }
    // act
    const LinearFit b = must(gyro::fit_line(t, y));
    gyro::StreamingLineFit s;
    for (int i = 0; i < n; ++i) s.add(t[static_cast<std::size_t>(i)], y[static_cast<std::size_t>(i)]);
    const LinearFit f = must(s.result());
    // check
    EXPECT_TRUE(near_rel("slope", f.slope, b.slope, 1e-12)) << "n=" << n;
    EXPECT_TRUE(near_rel("intercept", f.intercept, b.intercept, 1e-12)) << "n=" << n;
    EXPECT_TRUE(near_rel("r2", f.r2, b.r2, 1e-12)) << "n=" << n;
    EXPECT_EQ(f.points, static_cast<std::uint64_t>(n));
  }
}

TEST(Fit, MergedStreamsEqualOneStream) {
  // setup: one stream of 1000 points, and the same split 300 / 700
  gyro::StreamingLineFit whole, first, second;
  for (int i = 0; i < 1000; ++i) {
    const double t = 10.0 + 0.015 * i;
    const double y = 0.5 * std::cos(0.1 * i) + 0.002 * t;
    whole.add(t, y);
    (i < 300 ? first : second).add(t, y);
  }
  // act
  first.merge(second);
  // check
  const LinearFit a = must(whole.result());
  const LinearFit b = must(first.result());
  EXPECT_TRUE(near_rel("slope", b.slope, a.slope, 1e-12));
  EXPECT_TRUE(near_rel("intercept", b.intercept, a.intercept, 1e-12));
  EXPECT_TRUE(near_rel("r2", b.r2, a.r2, 1e-12));
  EXPECT_EQ(b.points, 1000u);
  EXPECT_EQ(first.points(), 1000u);
}

TEST(Fit, MergeIntoEmptyAndOfEmpty) {
  // setup: a fit of 600 points starting at t = 1e6, an empty fit
  gyro::StreamingLineFit full, empty, target;
  for (int i = 0; i < 600; ++i) full.add(1.0e6 + 0.015 * i, 0.25 + 0.003 * i + ((i % 3) - 1) * 0.01);
  // act
  target.merge(full);   // into an empty fit: adopts the points
  target.merge(empty);  // an empty fit: changes nothing
  // check
  const LinearFit a = must(full.result());
  const LinearFit b = must(target.result());
  EXPECT_EQ(b.points, 600u);
  EXPECT_TRUE(near_rel("slope", b.slope, a.slope, 1e-15));
  EXPECT_TRUE(near_rel("intercept", b.intercept, a.intercept, 1e-12));
  EXPECT_TRUE(near_rel("r2", b.r2, a.r2, 1e-15));
}

TEST(Fit, StreamingStateIsSmallAndFixed) {
  // O(1) memory: the state is a fixed-size object, whatever the point count
  static_assert(sizeof(gyro::StreamingLineFit) < 4096, "StreamingLineFit should stay a few KB");
  gyro::StreamingLineFit s;
  for (int i = 0; i < 5000; ++i) s.add(i, i);
  EXPECT_EQ(s.points(), 5000u);
}

TEST(Fit, FlatLineHasSlopeZeroAndR2One) {
  // setup: every y equal (SS_tot = 0), including a value that does not
  // round-trip through sum / n exactly
  const std::vector<double> t{0.0, 0.015, 0.03, 0.045};
  const std::vector<double> y(4, 0.1);
  // act
  const LinearFit b = must(gyro::fit_line(t, y));
  gyro::StreamingLineFit s;
  for (double ti : t) s.add(ti, 0.1);
  const LinearFit f = must(s.result());
  // check: the documented choice, R^2 = 1 for a perfect flat line
  for (const LinearFit* x : {&b, &f}) {
    EXPECT_EQ(x->slope, 0.0);
    EXPECT_EQ(x->intercept, 0.1);
    EXPECT_EQ(x->r2, 1.0);
  }
}

TEST(Fit, FewerThanTwoPointsIsAnError) {
  // setup
  const std::vector<double> none, one{1.0};
  gyro::StreamingLineFit s0, s1;
  s1.add(1.0, 2.0);
  // act
  const auto r0 = gyro::fit_line(none, none);
  const auto r1 = gyro::fit_line(one, one);
  const auto q0 = s0.result();
  const auto q1 = s1.result();
  // check
  for (const auto* r : {&r0, &r1, &q0, &q1}) {
    ASSERT_FALSE(r->ok());
    EXPECT_EQ(r->error().code, Errc::too_few_points);
    EXPECT_NE(r->error().message.find("at least 2 points"), std::string::npos) << r->error().message;
  }
}

TEST(Fit, AllTimesEqualIsRankDeficient) {
  // setup: 0.1 three times (its mean by sum / n is not exactly 0.1), and a
  // long stream at one t crossing block boundaries
  const std::vector<double> t{0.1, 0.1, 0.1}, y{1.0, 2.0, 3.0};
  gyro::StreamingLineFit s;
  for (int i = 0; i < 1000; ++i) s.add(1.0e6 + 0.1, 0.001 * i);
  // act
  const auto b = gyro::fit_line(t, y);
  const auto f = s.result();
  // check
  for (const auto* r : {&b, &f}) {
    ASSERT_FALSE(r->ok());
    EXPECT_EQ(r->error().code, Errc::rank_deficient);
    EXPECT_NE(r->error().message.find("two different t"), std::string::npos) << r->error().message;
  }
}

TEST(Fit, NonFiniteValuesAreAnError) {
  // setup
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> t{0, 1, 2, 3}, y_nan{0, nan, 2, 3}, y_inf{0, 1, inf, 3};
  gyro::StreamingLineFit s_nan, s_inf;
  for (int i = 0; i < 600; ++i) {
    s_nan.add(i, i == 7 ? nan : 1.0 * i);
    s_inf.add(i == 300 ? inf : 1.0 * i, 1.0);
  }
  // act
  const auto r1 = gyro::fit_line(t, y_nan);
  const auto r2 = gyro::fit_line(y_inf, t);
  const auto r3 = s_nan.result();
  const auto r4 = s_inf.result();
  // check
  for (const auto* r : {&r1, &r2, &r3, &r4}) {
    ASSERT_FALSE(r->ok());
    EXPECT_EQ(r->error().code, Errc::invalid_argument) << r->error().message;
  }
}

TEST(Fit, MismatchedLengthsAreAnError) {
  const std::vector<double> t{0, 1, 2}, y{0, 1};
  const auto r = gyro::fit_line(t, y);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_NE(r.error().message.find("3 and 2"), std::string::npos) << r.error().message;
}

TEST(Fit, ResetForgetsPoints) {
  gyro::StreamingLineFit s;
  for (int i = 0; i < 10; ++i) s.add(i, 100.0 * i);
  s.reset();
  s.add(0, 1);
  s.add(1, 3);
  const LinearFit f = must(s.result());
  EXPECT_EQ(f.points, 2u);
  EXPECT_DOUBLE_EQ(f.slope, 2.0);
  EXPECT_DOUBLE_EQ(f.intercept, 1.0);
}

}  // namespace
