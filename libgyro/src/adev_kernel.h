// adev_kernel.h (internal): the overlapping Allan deviation's inner sums,
// sum over k of (x[k+2m] - 2 x[k+m] + x[k])^2 for every averaging factor m
// over every segment of phase, pooled per factor. SIMD, cache-blocked and
// shared among threads; allan.cpp turns the sums into sigma(tau).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gyro::detail {

/// A run of consecutive usable values inside the caller's buffer.
struct Segment {
  std::size_t begin = 0;  ///< index of the first value
  std::size_t size = 0;   ///< number of values
  double sum = 0;         ///< sum of the values (split_finite only)
};

/// Phase points of a segment: an angle segment has `size` points; a rate
/// segment integrates to size + 1 points (x_0 = 0 implicit).
inline std::size_t phase_points(const Segment& s, bool implicit_zero) {
  return s.size + (implicit_zero ? 1 : 0);
}

/// Sum of squared second differences of one segment's phase at factor m and
/// the number of terms (0 when the segment is too short).
struct Pooled {
  double sum = 0;
  std::uint64_t terms = 0;
};

/// Pools every segment's squared second differences for every factor into
/// `pooled` (same order as `ms`), the chunks shared among `threads` threads.
void pool_segments(const double* base, const std::vector<Segment>& segs, const std::vector<std::uint64_t>& ms,
                   bool implicit_zero, unsigned threads, std::vector<Pooled>& pooled);

}  // namespace gyro::detail
