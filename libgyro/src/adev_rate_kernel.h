// adev_rate_kernel.h (internal): the overlapping Allan deviation's inner sums
// taken straight from a rate series, without integrating it to phase first,
// so that a const input needs no working copy of its size.
//
// With W_i = y_i + ... + y_{i+m-1} (the m-sample window sums) the phase
// second difference is x_{i+2m} - 2 x_{i+m} + x_i = tau0 (W_{i+m} - W_i) =
// tau0 D_i, and D_{i+1} = D_i + (y_{i+2m} - y_{i+m}) - (y_{i+m} - y_i): D is
// advanced one sample at a time. It starts afresh every few thousand steps
// from checkpoints of the mean-removed running sum (one value per 128
// samples, under 1 % of the input), so rounding cannot build up along a
// long series; the sums agree with the phase kernel's (adev_kernel.h) to
// rounding, not bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "adev_kernel.h"  // Segment, Pooled

namespace gyro::detail {

/// Pools every rate segment's squared second differences (as the phase of
/// the segment, mean removed, x_0 = 0, would give them: tau0^2 sum D_i^2,
/// n - 2m terms for n = size + 1 phase points) for every factor into
/// `pooled` (same order as `ms`), the work shared among `threads` threads.
/// The segments' values must be finite and their `sum` set. The result does
/// not depend on the thread count.
void pool_rate_segments(const double* base, const std::vector<Segment>& segs,
                        const std::vector<std::uint64_t>& ms, double tau0_s, unsigned threads,
                        std::vector<Pooled>& pooled);

}  // namespace gyro::detail
