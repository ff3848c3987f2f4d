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

// --- fit_line's blocks (gyro::kFitLineBlock points, two passes each) -------

constexpr std::size_t kB = gyro::kFitLineBlock;

/// A noisy drift-like series of n points (fixed seed), t from t0 s.
void noisy_series(std::size_t n, double t0, std::vector<double>& t, std::vector<double>& y,
                  std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.07);
  t.clear();
  y.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = t0 + 0.015 * static_cast<double>(i);
    t.push_back(ti);
    y.push_back(0.0366 + 0.0198 * (ti - t0) + noise(rng));
  }
}

LinearFit streamed(const std::vector<double>& t, const std::vector<double>& y) {
  gyro::StreamingLineFit s;
  for (std::size_t i = 0; i < t.size(); ++i) s.add(t[i], y[i]);
  return must(s.result());
}

TEST(Fit, FitLineAtItsBlockBoundariesMatchesReference) {
  // setup: lengths around one, two and many blocks, with and without a
  // remainder (a dropped or doubled point moves the slope by ~1/n >> 1e-12)
  for (std::size_t n : {std::size_t{2}, std::size_t{7}, kB - 1, kB, kB + 1, 2 * kB - 1, 2 * kB, 2 * kB + 1,
                        13 * kB, 13 * kB + 9, 37 * kB + kB - 1}) {
    std::vector<double> t, y;
    noisy_series(n, 100.0, t, y, n);
    const Reference ref = reference_fit(t, y);
    // act
    const LinearFit f = must(gyro::fit_line(t, y));
    // check
    EXPECT_EQ(f.points, n);
    EXPECT_TRUE(near_rel("slope", f.slope, ref.slope, 1e-12)) << "n=" << n;
    EXPECT_TRUE(near_rel("intercept", f.intercept, ref.intercept, 1e-12)) << "n=" << n;
    EXPECT_TRUE(near_rel("r2", f.r2, ref.r2, 1e-12)) << "n=" << n;
  }
}

TEST(Fit, FitLineWithHugeOutliersMatchesReference) {
  // setup: y ~ 1 with the series' first point at 1e8 (every block's
  // offsets are then taken from it in the streaming form, and fit_line's
  // first block is centred near 1e8 / block) and the first point of a later
  // block at -1e8: the centred sums must not cancel
  std::vector<double> t, y;
  noisy_series(5 * kB + 100, 0.0, t, y, 7);
  y[0] = 1.0e8;
  y[3 * kB] = -1.0e8;
  const Reference ref = reference_fit(t, y);
  // act
  const LinearFit b = must(gyro::fit_line(t, y));
  const LinearFit s = streamed(t, y);
  // check: fit_line keeps its means relative to its first block's centre,
  // ~5e4 (measured ~1e-15); the streaming form relative to the first
  // point, 1e8, whose ulp (1.5e-8) shows in the intercept (measured ~2e-13)
  EXPECT_TRUE(near_rel("slope", b.slope, ref.slope, 1e-13));
  EXPECT_TRUE(near_rel("intercept", b.intercept, ref.intercept, 1e-13));
  EXPECT_TRUE(near_rel("r2", b.r2, ref.r2, 1e-13));
  EXPECT_TRUE(near_rel("slope (streamed)", s.slope, ref.slope, 1e-12));
  EXPECT_TRUE(near_rel("intercept (streamed)", s.intercept, ref.intercept, 1e-12));
  EXPECT_TRUE(near_rel("r2 (streamed)", s.r2, ref.r2, 1e-12));
}

TEST(Fit, FitLineWithLargeOffsetsMatchesClosedForm) {
  // setup: t = 1e9 + i/64 s and y = a + t/1024 +- 0.25 (y ~ 1e6): every
  // value is exact in a double, so the closed form is the exact answer. A
  // one-pass sum of squares would lose everything here (t^2 ~ 1e18, ulp 128).
  const AlternatingLine line{1.0e9L, 1.0L / 64.0L, 0.0625L, 1.0L / 1024.0L, 0.25L, 6 * kB + 10};
  std::vector<double> t, y;
  for (std::uint64_t i = 0; i < line.n; ++i) {
    t.push_back(line.t(i));
    y.push_back(line.y(i));
  }
  const auto exact = line.exact();
  // act
  const LinearFit b = must(gyro::fit_line(t, y));
  const LinearFit s = streamed(t, y);
  // check: the intercept is extrapolated 1e9 s back from y ~ 1e6 (whose
  // ulp is 1.2e-10), so it keeps ~1e-13 of its ~600 (measured 6e-14)
  for (const LinearFit* f : {&b, &s}) {
    EXPECT_TRUE(near_rel("slope", f->slope, exact.slope, 1e-12));
    EXPECT_TRUE(near_rel("intercept", f->intercept, exact.intercept, 1e-11));
    EXPECT_TRUE(near_rel("r2", f->r2, exact.r2, 1e-12));
  }
}

TEST(Fit, FitLineWithJitteredTimesAtLargeOffsetMatchesReference) {
  // setup: t = 1e9 + 0.015 i s, jittered by +-2 ms, over four blocks and a
  // remainder: a block's centre (first t + mean offset) then rounds by up to
  // 6e-8 s, and the block means that the merges use must be corrected for it
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  std::normal_distribution<double> noise(0.0, 0.07);
  std::vector<double> t, y;
  for (std::size_t i = 0; i < 4 * kB + 3; ++i) {
    const double ti = 1.0e9 + 0.015 * static_cast<double>(i) + jitter(rng);
    t.push_back(ti);
    y.push_back(0.3 + 0.0033 * (ti - 1.0e9) + noise(rng));
  }
  const Reference ref = reference_fit(t, y);
  // act
  const LinearFit f = must(gyro::fit_line(t, y));
  // check
  EXPECT_TRUE(near_rel("slope", f.slope, ref.slope, 1e-12));
  EXPECT_TRUE(near_rel("intercept", f.intercept, ref.intercept, 1e-12));
  EXPECT_TRUE(near_rel("r2", f.r2, ref.r2, 1e-12));
}

TEST(Fit, FitLineAllTimesEqualAcrossBlocksIsRankDeficient) {
  // setup: one t over 3 blocks and a remainder, at a value (1e9 + 0.1) that
  // no sum / n reproduces exactly
  const std::size_t n = 3 * kB + 5;
  std::vector<double> t(n, 1.0e9 + 0.1), y;
  for (std::size_t i = 0; i < n; ++i) y.push_back(0.001 * static_cast<double>(i));
  // act
  const auto r = gyro::fit_line(t, y);
  // check
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::rank_deficient);
  EXPECT_NE(r.error().message.find("two different t"), std::string::npos) << r.error().message;
}

TEST(Fit, FitLineFlatLineAcrossBlocksIsExact) {
  // setup: y = 0.1 everywhere over 4 blocks and a remainder
  const std::size_t n = 4 * kB + 3;
  std::vector<double> t, y(n, 0.1);
  for (std::size_t i = 0; i < n; ++i) t.push_back(1.0e6 + 0.015 * static_cast<double>(i));
  // act
  const LinearFit f = must(gyro::fit_line(t, y));
  // check: exactly the flat line, R^2 = 1 (fit.h)
  EXPECT_EQ(f.slope, 0.0);
  EXPECT_EQ(f.intercept, 0.1);
  EXPECT_EQ(f.r2, 1.0);
}

TEST(Fit, FitLineSpreadOnlyBetweenBlocksMatchesReference) {
  // setup: t constant inside each block (its within-block spread is exactly
  // 0), different from block to block: all of S_tt comes from the merges
  const std::size_t n = 9 * kB + 17;
  std::vector<double> t, y;
  for (std::size_t i = 0; i < n; ++i) {
    const double block = static_cast<double>(i / kB);
    t.push_back(50.0 + 3.0 * block);
    y.push_back(0.2 * block + 0.01 * std::sin(0.3 * static_cast<double>(i)));
  }
  const Reference ref = reference_fit(t, y);
  // act
  const LinearFit f = must(gyro::fit_line(t, y));
  // check
  EXPECT_TRUE(near_rel("slope", f.slope, ref.slope, 1e-12));
  EXPECT_TRUE(near_rel("intercept", f.intercept, ref.intercept, 1e-12));
  EXPECT_TRUE(near_rel("r2", f.r2, ref.r2, 1e-12));
}

TEST(Fit, FitLineNonFiniteInAnyBlockIsAnError) {
  // setup: a NaN or infinity in the last point of the remainder, in the
  // last point of a full block (the vector loop), in a block's first point
  // (its offsets' origin), and in t as well as in y
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::size_t n, at;
    bool in_t;
    double value;
  };
  const Case cases[] = {{3 * kB + 100, 3 * kB + 99, false, nan},
                        {3 * kB, 3 * kB - 1, false, nan},
                        {3 * kB, 2 * kB, true, nan},
                        {3 * kB + 1, 3 * kB, true, inf},
                        {2 * kB + 50, kB + 8, false, -inf},
                        {kB, 0, true, inf}};
  for (const Case& c : cases) {
    std::vector<double> t, y;
    noisy_series(c.n, 0.0, t, y, 3);
    (c.in_t ? t : y)[c.at] = c.value;
    // act
    const auto r = gyro::fit_line(t, y);
    // check
    ASSERT_FALSE(r.ok()) << "n=" << c.n << " at=" << c.at;
    EXPECT_EQ(r.error().code, Errc::invalid_argument) << r.error().message;
  }
}

TEST(Fit, FitLineMatchesStreamingAndLongDoubleOnAMillionRandomPoints) {
  // setup: 10^6 points at random times (uniform over 1e4 s, unsorted) from
  // t = 3e5 s, y a line plus Gaussian noise (fixed seed)
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> when(3.0e5, 3.1e5);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<double> t, y;
  for (int i = 0; i < 1'000'000; ++i) {
    const double ti = when(rng);
    t.push_back(ti);
    y.push_back(-4.0 + 2.5e-4 * (ti - 3.0e5) + noise(rng));
  }
  const Reference ref = reference_fit(t, y);
  // act
  const LinearFit b = must(gyro::fit_line(t, y));
  const LinearFit s = streamed(t, y);
  // check
  for (const LinearFit* f : {&b, &s}) {
    EXPECT_EQ(f->points, 1'000'000u);
    EXPECT_TRUE(near_rel("slope", f->slope, ref.slope, 1e-12));
    EXPECT_TRUE(near_rel("intercept", f->intercept, ref.intercept, 1e-12));
    EXPECT_TRUE(near_rel("r2", f->r2, ref.r2, 1e-12));
  }
  EXPECT_TRUE(near_rel("slope (batch vs streamed)", b.slope, s.slope, 1e-12));
}

}  // namespace
