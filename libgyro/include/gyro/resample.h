// gyro/resample.h: an irregularly timed recording (a logger reading in
// bursts) put on a uniform time grid, so that the Allan deviation's
// tau = m * tau0 holds with tau0 = the bin length S. Rate samples are
// averaged into bins, an angle is interpolated at the grid times, and a gap
// stays a gap (NaN), never filled. When binning is sound and how to read the
// curve: docs/allan.md, "Resampling irregular timestamps".
//
//   auto r = gyro::resample_rate(t_s, rate_dps, 0.2);
//   if (!r) return fail(r.error());
//   print(r->stats.bins, r->stats.empty_bins, r->stats.mean_samples_per_bin);
//   auto curve = gyro::allan_from_rate_in_place(r->value, 0.2);
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "gyro/result.h"

namespace gyro {

/// What a resampling did, for the user to judge the bins by.
struct ResampleStats {
  double bin_s = 0;            ///< S, seconds
  std::size_t bins = 0;        ///< grid bins (angle input: grid times) over all grids, empty ones included
  std::size_t empty_bins = 0;  ///< bins that are gaps (rate: no sample; angle: grid time left NaN)
  std::size_t gaps = 0;        ///< runs of empty bins (each one NaN entry in the output)
  std::size_t grids = 0;       ///< grids started (1 + restarts at a non-finite or backward timestamp)
  std::size_t binned = 0;      ///< samples counted into bins (finite time and value; the JSON's "samples")
  std::size_t dropped = 0;     ///< samples not counted: NaN/inf value or time
  double mean_samples_per_bin = 0;  ///< binned / bins holding at least one; 0 when none does
  /// Rate input: sqrt(mean(1/k) * mean(k)) over the bins holding k >= 1
  /// samples; 1 when every bin holds as many. With independent samples of
  /// noise sigma a bin's mean has variance sigma^2 / k, so white rate noise
  /// (the angle random walk) reads this factor higher than from a logger
  /// taking the same samples per second evenly. NaN for angle input or
  /// without a sample.
  double white_noise_factor = std::numeric_limits<double>::quiet_NaN();
};

/// A resampled series: entry i is one bin (value, count, t_s its grid time)
/// or a NaN entry (a run of empty bins: count 0 and t_s the first empty
/// bin's time; or a grid restart: count 0 and t_s NaN). A non-finite
/// timestamp (the separator between two pooled files) or one going
/// backwards (for angle input: not increasing) ends a grid; the next finite
/// timestamp starts a new one. A run of empty bins is one NaN entry, since
/// the Allan deviation splits the same way at one NaN or many, so the output
/// never has more than about twice the input's entries, however long the
/// pauses.
struct ResampledSeries {
  std::vector<double> value;       ///< rate: bin mean (deg/s); angle: interpolated angle (deg); NaN = gap
  std::vector<std::size_t> count;  ///< samples with t in [t_s, t_s + S) (for a run: in its bins)
  std::vector<double> t_s;         ///< the entry's grid time t0 + k S, seconds
  ResampleStats stats;
};

/// Rate samples (deg/s) at the times `t_s` (seconds, in recording order)
/// averaged into bins of `bin_s` = S seconds on a grid from the first
/// timestamp t0: bin k holds the samples with t0 + k S <= t < t0 + (k+1) S
/// (a time within a billionth of a bin, or the rounding of the timestamps,
/// below an edge counts as on it: 0.3 / 0.1 is 2.9999999999999996 in
/// doubles). Each bin is the plain mean of its samples, and its count is
/// kept. A NaN rate (a lost slot) does not count; a bin without a counted
/// sample is a gap (NaN), nothing is interpolated. A grid ends with the bin
/// of its last counted sample. Fails with
/// invalid_argument when the sizes differ, `bin_s` is not finite and > 0, or
/// a grid would need more than 2^52 bins (S far too small for the span). An
/// input with no finite timestamp gives an empty series (grids = 0).
Result<ResampledSeries> resample_rate(std::span<const double> t_s, std::span<const double> rate_dps,
                                      double bin_s);

/// Angle samples (deg) at the times `t_s` interpolated linearly at the grid
/// times t0 + k S, k >= 0, between the two samples around each, up to the
/// last timestamp of each grid; a grid time equal to a sample's time takes
/// that sample. A grid time inside a gap is NaN (a line across a pause would
/// invent the rate there): a gap is a step between two adjacent samples
/// longer than S, a NaN angle, or a grid restart. Same failures as
/// resample_rate.
Result<ResampledSeries> resample_angle(std::span<const double> t_s, std::span<const double> angle_deg,
                                       double bin_s);

}  // namespace gyro
