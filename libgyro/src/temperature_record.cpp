// temperature_record: an IMU stream's t_s, temp_c and gyro columns (see
// gyro/temperature_record.h).
#include "gyro/temperature_record.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gyro/imu_log.h"
#include "gyro/recording_reader.h"

namespace gyro {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

constexpr const char* kRecordHint = "record with 'gyro-capture stream --channels gx,gy,gz,temp'";

}  // namespace

Result<TemperatureRecord> read_temperature_record(const std::filesystem::path& path) {
  const std::string name = path.generic_string();
  auto head = read_recording_head(path);
  if (!head) return std::move(head).error();
  if (head->kind != RecordingKind::imu_stream) {
    const char* kind = head->kind == RecordingKind::rate_stream ? "a rate stream (Z only, no temperature)"
                       : head->kind == RecordingKind::run_log   ? "a run log (no temperature)"
                                                                : "not an IMU stream";
    return make_error(Errc::invalid_argument,
                      fmt::format("{}: {}: the temperature analyses read an IMU stream ('{}' on its first "
                                  "line) with a temp_c column; {}",
                                  name, kind, kImuLogMagic, kRecordHint));
  }
  const std::string temp(column_name(ImuChannel::temp));
  const auto& cols = head->columns;
  if (std::find(cols.begin(), cols.end(), temp) == cols.end()) {
    return make_error(Errc::missing_metadata,
                      fmt::format("{}: no {} column (its columns: {}): the die temperature is needed; {}",
                                  name, temp, joined(cols), kRecordHint));
  }
  TemperatureRecord rec;
  rec.source = name;
  for (const std::string& c : cols) {
    for (const ImuChannel g : {ImuChannel::gx, ImuChannel::gy, ImuChannel::gz}) {
      if (c == column_name(g)) rec.axes.push_back(c);
    }
  }
  // The temperature is read as a "rate" column in deg/s: the reader leaves
  // deg/s values as they are, so deg C comes through unchanged.
  RecordingLayout layout;
  layout.rate_columns = {temp};
  layout.rate_columns.insert(layout.rate_columns.end(), rec.axes.begin(), rec.axes.end());
  auto reader = RecordingReader::open(path, layout);
  if (!reader) return std::move(reader).error();
  rec.rate_dps.assign(rec.axes.size(), {});
  for (;;) {
    auto batch = reader->next_batch();
    if (!batch) return std::move(batch).error();
    if (batch->rows() == 0) break;
    rec.t_s.insert(rec.t_s.end(), batch->t_s.begin(), batch->t_s.end());
    for (std::size_t i = 0; i < batch->rows(); ++i) {
      const double t = batch->rate_dps(i, 0);
      rec.temp_c.push_back(t);
      if (std::isnan(t)) ++rec.lost_rows;
      for (std::size_t k = 0; k < rec.axes.size(); ++k) rec.rate_dps[k].push_back(batch->rate_dps(i, k + 1));
    }
  }
  return rec;
}

}  // namespace gyro
