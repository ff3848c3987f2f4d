// decimate: the streaming M4 decimator against a brute-force M4 over the
// whole stream held in memory (fixed buckets of width() points), plus the
// properties a plot relies on: bounded size, stream order, spikes, the first
// and last point, non-finite input skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "gyro/decimate.h"

namespace {

using gyro::MinMaxDecimator;
using gyro::XYPoint;

/// M4 over `pts` held whole: buckets of `width` consecutive points; of each,
/// the first, last, min-y and max-y (earliest on ties), in stream order, once each.
std::vector<std::size_t> brute_force_m4(const std::vector<XYPoint>& pts, std::uint64_t width) {
  std::vector<std::size_t> keep;
  for (std::size_t start = 0; start < pts.size(); start += width) {
    const std::size_t end = std::min(pts.size(), static_cast<std::size_t>(start + width));
    std::size_t lo = start, hi = start;
    for (std::size_t i = start; i < end; ++i) {
      if (pts[i].y < pts[lo].y) lo = i;
      if (pts[i].y > pts[hi].y) hi = i;
    }
    std::vector<std::size_t> b{start, lo, hi, end - 1};
    std::sort(b.begin(), b.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
    keep.insert(keep.end(), b.begin(), b.end());
  }
  return keep;
}

std::vector<XYPoint> random_walk(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, 0.01);
  std::vector<XYPoint> pts;
  double y = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    y += step(rng);
    pts.push_back({0.015 * static_cast<double>(i), y});
  }
  return pts;
}

void expect_same(const std::vector<XYPoint>& got, const std::vector<XYPoint>& all,
                 const std::vector<std::size_t>& want_index, const char* what) {
  ASSERT_EQ(got.size(), want_index.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].x, all[want_index[i]].x) << what << ": point " << i;
    EXPECT_EQ(got[i].y, all[want_index[i]].y) << what << ": point " << i;
  }
}

TEST(Decimate, ShortStreamKeptWhole) {
  // setup: fewer points than the bucket limit (2000 / 4 = 500)
  const auto all = random_walk(500, 1);
  MinMaxDecimator d(2000);
  // act
  for (const auto& p : all) d.add(p.x, p.y);
  // check: width 1, every point, in order
  EXPECT_EQ(d.width(), 1u);
  std::vector<std::size_t> every(all.size());
  for (std::size_t i = 0; i < every.size(); ++i) every[i] = i;
  expect_same(d.points(), all, every, "500 points");
}

TEST(Decimate, EqualsBruteForceM4AtEveryLength) {
  // Lengths around the doublings (500, 1000, 2000, ...) and in between,
  // including partial last buckets.
  for (std::size_t n : {501u, 777u, 1000u, 1001u, 4000u, 4097u, 10007u, 123457u}) {
    // setup
    const auto all = random_walk(n, static_cast<unsigned>(n));
    MinMaxDecimator d(2000);
    // act
    for (const auto& p : all) d.add(p.x, p.y);
    const auto got = d.points();
    // check: the result is M4 with buckets of width(), a power of two that
    // leaves at most 500 buckets
    const std::uint64_t w = d.width();
    EXPECT_EQ(w & (w - 1), 0u) << "n=" << n;
    const std::uint64_t buckets = (n + w - 1) / w;
    EXPECT_LE(buckets, 500u) << "n=" << n;
    EXPECT_GT(buckets, 250u) << "n=" << n << ": width grew more than needed";
    EXPECT_LE(got.size(), d.max_points()) << "n=" << n;
    EXPECT_EQ(d.count(), n);
    expect_same(got, all, brute_force_m4(all, w), "streamed vs brute-force M4");
  }
}

TEST(Decimate, SingleReadingSpikesSurvive) {
  // setup: 1e6 flat points with one spike up and one down, far apart
  MinMaxDecimator d(2000);
  const std::size_t n = 1000000, up = 123457, down = 876543;
  // act
  for (std::size_t i = 0; i < n; ++i) {
    const double y = i == up ? 5.0 : i == down ? -3.0 : 0.001 * std::sin(static_cast<double>(i) * 0.01);
    d.add(static_cast<double>(i), y);
  }
  const auto got = d.points();
  // check
  ASSERT_LE(got.size(), 2000u);
  const auto hi = std::max_element(got.begin(), got.end(), [](auto a, auto b) { return a.y < b.y; });
  const auto lo = std::min_element(got.begin(), got.end(), [](auto a, auto b) { return a.y < b.y; });
  EXPECT_EQ(hi->y, 5.0);
  EXPECT_EQ(hi->x, static_cast<double>(up));
  EXPECT_EQ(lo->y, -3.0);
  EXPECT_EQ(lo->x, static_cast<double>(down));
  EXPECT_EQ(got.front().x, 0.0) << "the first point is kept";
  EXPECT_EQ(got.back().x, static_cast<double>(n - 1)) << "the last point is kept";
  for (std::size_t i = 1; i < got.size(); ++i) ASSERT_LT(got[i - 1].x, got[i].x) << "stream order at " << i;
}

TEST(Decimate, NonFiniteSkippedAndCounted) {
  // setup
  MinMaxDecimator d(16);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // act
  d.add(0.0, 1.0);
  d.add(nan, 2.0);
  d.add(1.0, inf);
  d.add(2.0, -inf);
  d.add(3.0, 4.0);
  // check
  EXPECT_EQ(d.count(), 2u);
  EXPECT_EQ(d.skipped(), 3u);
  const auto got = d.points();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].y, 1.0);
  EXPECT_EQ(got[1].y, 4.0);
}

TEST(Decimate, TinyLimitsAreRaisedAndEmptyStreamIsEmpty) {
  // setup / act
  MinMaxDecimator tiny(1);
  MinMaxDecimator odd(2004);  // 2004 / 4 = 501 buckets -> 500 (even)
  // check
  EXPECT_EQ(tiny.max_points(), 8u);
  EXPECT_EQ(odd.max_points(), 2000u);
  EXPECT_TRUE(tiny.points().empty());
  for (int i = 0; i < 100000; ++i) tiny.add(i, (i % 7) - 3.0);
  EXPECT_LE(tiny.points().size(), 8u);
  EXPECT_EQ(tiny.points().front().x, 0.0);
  EXPECT_EQ(tiny.points().back().x, 99999.0);
}

}  // namespace
