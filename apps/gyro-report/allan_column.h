// gyro-report allan's results: the series pooled from the files and, for
// each rate column (or the yaw angle), its curve, fitted terms and split
// notes. allan_command.cpp makes them; allan_text.h, allan_json.h and
// allan_plot.h write them out.
//
//   ColumnResult r;
//   r.split = summarise_split(curve, pooled);
//   r.curve = std::move(curve);
//   text += mean_terms_text(gyro_axes(results), "noise terms", gyro_term_table());
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "allan_fit_window.h"
#include "allan_term_text.h"
#include "gyro/allan.h"
#include "gyro/noise_terms.h"
#include "gyro/resample.h"
#include "gyro/still_series.h"

namespace gyro::report {

/// The series read from the files (gyro/still_series.h) and, with
/// --resample, what the bins were.
struct PooledSeries : StillSeries {
  std::optional<ResampleStats> resample;
};

/// What the split notes say, with our file boundaries told apart.
struct SplitSummary {
  std::size_t segments = 0, file_boundaries = 0, time_gaps = 0, non_finite = 0, short_segments = 0;
  std::vector<std::string> notes;  ///< the notes printed and in the JSON's "notes", in order
};

/// The split of curve `c` computed from `p`: the NaN separators put between
/// files and at time gaps are not counted as NaN values, and resampled bins
/// count their runs of empty bins as time gaps.
[[nodiscard]] SplitSummary summarise_split(const AllanCurve& c, const PooledSeries& p);

/// One rate column's (or the yaw angle's) curve and terms.
struct ColumnResult {
  std::string name;    ///< the column of another logger's recording (empty: our own formats)
  bool accel = false;  ///< an IMU stream's accelerometer column (in g, allan_imu.h)
  AllanCurve curve;
  SplitSummary split;
  NoiseFit fit;
  FitReport report;             ///< the taus used, the filter, whether the terms hold (allan_fit_window.h)
  bool noise_from_fit = false;  ///< the noise column from the fitted terms (not --edf-noise)
};

/// The gyro columns (or the yaw angle) of `results`, in order, as
/// allan_term_text.h and allan_imu.h take them; they point into `results`.
[[nodiscard]] std::vector<AxisFit> gyro_axes(const std::vector<ColumnResult>& results);

/// The accelerometer columns of `results`, in order; they point into `results`.
[[nodiscard]] std::vector<AxisFit> accel_axes(const std::vector<ColumnResult>& results);

}  // namespace gyro::report
