// gyro/still_series.h: the files of a still recording made into the series
// the Allan deviation takes. One or several run logs (yaw_deg, gyro/log.h),
// rate streams (rate_dps, gyro/rate_log.h), IMU streams (every gyro column,
// gyro/imu_log.h) or recordings of another logger (named columns and units,
// gyro/recording_reader.h), one kind, pooled: a NaN between two files ends a
// segment. It also measures the time steps (gyro/sampling.h) and, for rate
// data, finds tau0 and marks the time gaps (gyro/rate_series.h).
//
//   gyro::StillSeriesOptions opt;  // gap factor 1.5, our own formats
//   auto s = gyro::read_still_series(files, opt);
//   if (!s) return fail(s.error().message);
//   auto curve = s->kind == gyro::StillInput::angle
//                    ? gyro::allan_from_timed_angle(s->t_s, s->values[0], allan_opt)
//                    : gyro::allan_from_rate_in_place(s->values[0], s->rate_tau0_s, allan_opt);
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/recording_reader.h"
#include "gyro/result.h"
#include "gyro/sampling.h"

namespace gyro {

/// What the series holds: a yaw angle (a run log) or a rate in deg/s.
enum class StillInput : std::uint8_t { angle, rate };

/// The die temperature over the record (an IMU stream's temp_c, every file
/// in order; lost slots skipped).
struct TemperatureSummary {
  std::string column;
  double first_c = 0, last_c = 0, min_c = 0, max_c = 0, sum_c = 0;
  std::uint64_t readings = 0;  ///< finite values (the JSON's "samples")
  std::uint64_t lost = 0;      ///< NaN values skipped

  /// Counts `v`: a finite one into the summary, a NaN as lost.
  void add(double v) noexcept;
  /// The mean of the finite values; only meaningful when readings > 0.
  [[nodiscard]] double mean_c() const noexcept { return sum_c / static_cast<double>(readings); }
};

/// How read_still_series() reads the files.
struct StillSeriesOptions {
  /// A time step outside [tau0/G, tau0*G] splits the series; > 1.
  double gap_factor = 1.5;
  /// Set: every file is another logger's recording read with this layout.
  /// Unset: the files' kind is told from their first line and header row.
  std::optional<RecordingLayout> layout;
  /// Rate data to be resampled: t_s is kept (aligned with values) and time
  /// gaps do not split the values (the empty bins will).
  bool keep_rate_times = false;
  /// IMU streams read without a layout: the accelerometer columns (ax_g,
  /// ay_g, az_g, in g) too, after the gyro columns in `values` and in
  /// layout->rate_columns (false: the gyro columns alone).
  bool imu_accel = false;
};

/// Everything read from the files, pooled (a NaN separator between files).
struct StillSeries {
  StillInput kind = StillInput::angle;
  /// The timestamps, aligned with each of `values`: always for angle data,
  /// for rate data only with keep_rate_times (else empty).
  std::vector<double> t_s;
  /// yaw_deg (one), or the rate in deg/s of each rate column (rate_dps, an
  /// IMU stream's gyro columns, or the layout's rate columns). Rate data
  /// without keep_rate_times carries a NaN at each time gap too.
  std::vector<std::vector<double>> values;
  /// The layout the rate columns were read with (the one asked for, or an
  /// IMU stream's gyro columns); unset for run logs and rate streams.
  std::optional<RecordingLayout> layout;
  std::size_t file_boundaries = 0;  ///< NaN separators put between files
  std::size_t rate_time_gaps = 0;   ///< rate data: the time gaps marked (first column)
  double rate_tau0_s = 0;           ///< rate data: tau0 (gyro/rate_series.h); > 0
  SamplingStats sampling;  ///< the time steps of all files at gap_factor (separators not counted as NaN)
  SamplingStats sampling_at_bound;    ///< the same at kTauStepBound (the widest sound window)
  std::vector<std::string> warnings;  ///< the readers' warnings, in file order
  bool imu = false;                   ///< every file is an IMU stream
  /// IMU streams: the first file's accelerometer columns ("ax_g, ay_g";
  /// empty: none), read into `values` only with imu_accel.
  std::string accel_columns;
  /// IMU streams with a temp_c column: the die temperature over the record.
  std::optional<TemperatureSummary> temperature;
};

/// Reads and pools `files` (at least one). Errors (each a message naming the
/// file and what to do): a file that cannot be read or parsed, files of
/// different kinds (run log, rate stream, IMU stream), an IMU stream without
/// a gyro column, a file of neither of our formats without a layout, rate
/// data with fewer than 2 increasing timestamps. The remedies name the
/// options of `gyro-report allan` (--time-column, --rate-column, ...), the
/// program whose users read them. Memory: our rate streams are read
/// straight into the pooled series (sized from the files, the gaps marked in
/// place), so at most t_s and the rate, 2 x 8 bytes a sample, are held.
Result<StillSeries> read_still_series(std::span<const std::string> files, const StillSeriesOptions& options);

/// One rate recording already in memory: its timestamps (seconds, in
/// recording order) and rates (deg/s, NaN for a lost sample), of equal
/// length, and the `# interval_us` it states, if any.
struct RateRecording {
  std::vector<double> t_s;
  std::vector<double> rate_dps;
  std::optional<double> interval_us;
};

/// The in-memory entry: `recordings` pooled as read_still_series() pools
/// our rate streams (a NaN between two, the time steps measured at
/// options.gap_factor, tau0 from them or the stated intervals, the time gaps
/// marked, or t_s kept with options.keep_rate_times; layout and imu_accel
/// are not used). Errors start with `source` (what the user calls the
/// recordings): none given or lengths that differ (invalid_argument), fewer
/// than 2 increasing timestamps (too_few_points). The rows are copied.
Result<StillSeries> pool_rate_recordings(std::span<const RateRecording> recordings,
                                         const StillSeriesOptions& options, std::string_view source);

}  // namespace gyro
