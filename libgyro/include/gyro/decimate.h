// gyro/decimate.h: a stream of (x, y) points thinned for plotting, spikes kept.
//
// A run log has thousands to millions of readings; a figure a few hundred
// pixels wide. MinMaxDecimator takes the points one at a time (it never holds
// the stream) and keeps at most `max_points` of them, chosen so that a line
// through what it keeps looks like a line through everything (the M4 rule;
// why and how: docs/design.md, "How the plot traces are thinned").
//
//   gyro::MinMaxDecimator d(2000);
//   for (const gyro::LogRow& r : batch) d.add(r.t_s, r.yaw_deg);
//   std::vector<gyro::XYPoint> pts = d.points();   // <= 2000, in stream order
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gyro {

/// One kept point, in the units the caller gave (e.g. t_s and yaw_deg).
struct XYPoint {
  double x;  ///< abscissa (e.g. seconds)
  double y;  ///< ordinate (e.g. degrees)
};

/// Streaming min/max (M4) decimation: O(max_points) memory whatever the
/// stream's length, each add() O(1) amortised. Never fails.
class MinMaxDecimator {
 public:
  /// Keeps at most `max_points` points (values below 8 are taken as 8; the
  /// bucket count limit is max_points / 4 rounded down to an even number).
  explicit MinMaxDecimator(std::size_t max_points = 2000) noexcept;

  /// Adds the next point of the stream. A non-finite x or y is skipped
  /// (counted by skipped()).
  void add(double x, double y);

  /// The kept points in stream order: the stream cut into consecutive
  /// buckets of width() finite points, each bucket's first, last,
  /// smallest-y and largest-y point (ties: the earliest; a point kept for
  /// several roles appears once). So a single-reading spike is never lost,
  /// and the first, last, minimum and maximum of the stream are always kept.
  /// At most max_points(); every point when count() <= max_points() / 4.
  [[nodiscard]] std::vector<XYPoint> points() const;

  /// Finite points added so far.
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  /// Non-finite points skipped so far.
  [[nodiscard]] std::uint64_t skipped() const noexcept { return skipped_; }
  /// Points per bucket now (a power of two: 1 at first, doubled whenever the
  /// bucket count would pass max_points() / 4; the last bucket may hold
  /// fewer). Buckets count points, not x units.
  [[nodiscard]] std::uint64_t width() const noexcept { return width_; }
  /// The most points points() returns.
  [[nodiscard]] std::size_t max_points() const noexcept { return max_buckets_ * 4; }

 private:
  struct Kept {
    std::uint64_t index;  // position in the stream of finite points
    XYPoint p;
  };
  struct Bucket {
    Kept first, last, min, max;
    std::uint64_t size;  // points in the bucket
  };
  void compact();

  std::vector<Bucket> buckets_;
  std::size_t max_buckets_;
  std::uint64_t width_ = 1;
  std::uint64_t count_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace gyro
