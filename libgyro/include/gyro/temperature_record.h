// gyro/temperature_record.h: the columns of an IMU stream (gyro/imu_log.h)
// that the temperature analyses need: t_s, the die temperature temp_c and
// the gyro columns it has (gx_dps, gy_dps, gz_dps), read whole into memory
// (a warm-up record is minutes, not hours). Lost slots stay NaN rows.
//
//   auto r = gyro::read_temperature_record("warmup.csv");
//   if (!r) return fail(r.error().message);  // names the file and what to record
//   auto k = gyro::fit_temperature_coefficient(r->t_s, r->temp_c, r->rate_dps[0], {});
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "gyro/result.h"

namespace gyro {

/// One IMU stream's time, temperature and gyro columns, aligned row by row.
struct TemperatureRecord {
  std::string source;                         ///< the path as given
  std::vector<double> t_s;                    ///< seconds since the first row
  std::vector<double> temp_c;                 ///< die temperature, deg C; NaN for a lost slot
  std::vector<std::string> axes;              ///< the gyro columns present, in file order ("gx_dps", ...)
  std::vector<std::vector<double>> rate_dps;  ///< per axis of `axes`, deg/s; NaN for a lost slot
  std::size_t lost_rows = 0;                  ///< rows whose temp_c is NaN
};

/// Reads `path`, which must be an IMU stream with a temp_c column. Errors,
/// each naming the file and what to do: io_error (cannot read),
/// invalid_argument (not an IMU stream: it names the kind and how to record
/// one), missing_metadata (no temp_c column: it lists the columns and says
/// to record with --channels gx,gy,gz,temp), parse_error (a malformed row,
/// file:line). A file without gyro columns is read (axes empty): the
/// warm-up needs the temperature only; callers that fit rates check axes.
Result<TemperatureRecord> read_temperature_record(const std::filesystem::path& path);

}  // namespace gyro
