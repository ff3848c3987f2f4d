// allan_noise_id.h (internal): the noise type of every point of an Allan
// curve, read from the curve's own local slopes (AllanOptions::auto_noise);
// the EDF of each point depends on it (allan_edf, gyro/allan.h); and the
// EDF and interval of a point for the noise type it has.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "gyro/allan.h"

namespace gyro::detail {

/// Sets AllanPoint::noise of every point of `pts` (tau increasing, adev_dps,
/// terms and m filled in): from its smoothed local slope, lone jumps
/// smoothed out, white phase only at the short end (see the .cpp).
void identify_noise(std::vector<AllanPoint>& pts);

/// Sets pt.edf (allan_edf for pt.noise at pt.m, summed over the segments of
/// `segment_points` angle points each) and pt.ci_low_dps / ci_high_dps, the
/// chi-squared interval at `confidence` in (0, 1) around pt.adev_dps; an EDF
/// chi2_quantile cannot take gives [0, inf).
void set_edf_and_interval(AllanPoint& pt, std::span<const std::size_t> segment_points, double confidence);

}  // namespace gyro::detail
