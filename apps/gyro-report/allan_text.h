// gyro-report allan's text: the time-step block on stderr, and on stdout
// each column's table of the curve with its fit report and terms, and the
// die temperature line of an IMU stream.
//
//   fmt::print(stderr, "{}", sampling_block(files, "t_s", pooled.sampling));
//   fmt::print("{}", allan_text(files, pooled, results, options.confidence));
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "allan_column.h"
#include "gyro/sampling.h"
#include "gyro/still_series.h"

namespace gyro::report {

/// The time-step block printed before any curve (gyro/sampling.h): four
/// lines, each ending in '\n'; the column name and the files escaped.
[[nodiscard]] std::string sampling_block(const std::vector<std::string>& files, std::string_view time_column,
                                         const SamplingStats& s);

/// One column's text: what was read, the resample line and split notes, the
/// table (tau, m, ADEV and its interval at `confidence`, EDF, noise type),
/// the fit report and the IEEE 952 terms (in g units for an accel column).
[[nodiscard]] std::string column_text(const std::vector<std::string>& files, const PooledSeries& p,
                                      const ColumnResult& r, double confidence);

/// The whole stdout text of `results` (at least one): each column's
/// column_text(), a blank line between them; for an IMU stream of several
/// gyro axes, each term's mean over them; the same for several
/// accelerometer axes; and the temperature_text() when there is one.
[[nodiscard]] std::string allan_text(const std::vector<std::string>& files, const PooledSeries& p,
                                     const std::vector<ColumnResult>& results, double confidence);

/// The die temperature over the record, one line after a blank one.
[[nodiscard]] std::string temperature_text(const TemperatureSummary& t);

}  // namespace gyro::report
