// still_series: the files of a still recording pooled into the series the
// Allan deviation takes (see gyro/still_series.h).
#include "gyro/still_series.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include "gyro/imu_log.h"
#include "gyro/log.h"
#include "gyro/name_list.h"
#include "gyro/rate_log.h"
#include "gyro/rate_series.h"
#include "huge_pages.h"

namespace gyro {

void TemperatureSummary::add(double v) noexcept {
  if (!std::isfinite(v)) {
    ++lost;
    return;
  }
  if (readings == 0) first_c = min_c = max_c = v;
  last_c = v;
  min_c = std::min(min_c, v);
  max_c = std::max(max_c, v);
  sum_c += v;
  ++readings;
}

namespace {

/// Appends one run log's t_s and yaw_deg (streamed in batches).
Result<void> read_angle_log(const std::string& path, StillSeries& out) {
  auto reader = LogReader::open(path);
  if (!reader) return std::move(reader).error();
  for (;;) {
    auto batch = reader->next_batch();
    if (!batch) return std::move(batch).error();
    if (batch->empty()) break;
    for (const LogRow& row : *batch) {
      out.t_s.push_back(row.t_s);
      out.values[0].push_back(row.yaw_deg);
    }
  }
  for (const std::string& w : reader->warnings()) out.warnings.push_back(w);
  return {};
}

/// Reads one recording of another logger or an IMU stream
/// (gyro/recording_reader.h): its time to `t_s`, each rate column to
/// `rates[k]` (this file only), and with `temperature` its column of that
/// name into the summary.
Result<void> read_recording(const std::string& path, const RecordingLayout& rate_layout,
                            std::vector<double>& t_s, std::vector<std::vector<double>>& rates,
                            std::vector<std::string>& warnings, TemperatureSummary* temperature) {
  RecordingLayout layout = rate_layout;
  // The die temperature in the same read: a plain column, in deg C whatever
  // unit the rates are read in.
  if (temperature) layout.plain_columns = {temperature->column};
  auto reader = RecordingReader::open(path, layout);
  if (!reader) return std::move(reader).error();
  const std::size_t columns = layout.rate_columns.size();
  rates.assign(columns, {});
  for (;;) {
    auto batch = reader->next_batch();
    if (!batch) return std::move(batch).error();
    if (batch->rows() == 0) break;
    t_s.insert(t_s.end(), batch->t_s.begin(), batch->t_s.end());
    for (std::size_t k = 0; k < columns; ++k) {
      for (std::size_t i = 0; i < batch->rows(); ++i) rates[k].push_back(batch->rate_dps(i, k));
    }
    if (temperature) {
      for (std::size_t i = 0; i < batch->rows(); ++i) temperature->add(batch->rate_dps(i, columns));
    }
  }
  for (const std::string& w : reader->warnings()) warnings.push_back(w);
  return {};
}

/// An IMU stream's gyro columns (gx_dps, gy_dps, gz_dps, those it has, in
/// its order) against t_s, in deg/s; an error when it has none.
Result<RecordingLayout> imu_gyro_layout(const std::string& path, const RecordingHead& head) {
  RecordingLayout layout;
  layout.rate_columns.clear();
  for (const std::string& c : head.columns) {
    for (const ImuChannel g : {ImuChannel::gx, ImuChannel::gy, ImuChannel::gz}) {
      if (c == column_name(g)) layout.rate_columns.push_back(c);
    }
  }
  if (layout.rate_columns.empty()) {
    std::string names;
    for (const std::string& c : head.columns) names += (names.empty() ? "" : ", ") + c;
    return make_error(
        Errc::missing_metadata,
        fmt::format("{}: an IMU stream without a gyro column (its columns: {}): allan needs gx_dps, "
                    "gy_dps or gz_dps; record with 'gyro-capture stream --channels gx,gy,gz,...' "
                    "(allan analyses the accelerometer columns beside them), or name a column with "
                    "--rate-column",
                    path, names));
  }
  return layout;
}

/// The time steps of `t_s` (the files' timestamps, `separators` NaN put
/// between files) at the asked gap factor and at kTauStepBound, the window a
/// refusal reports; measured once when the two are the same (the default).
void measure_steps(StillSeries& p, std::span<const double> t_s, std::size_t separators, double gap_factor) {
  p.sampling = measure_sampling(t_s, gap_factor);
  p.sampling.non_finite -= separators;  // our separators are not the files' NaN
  if (gap_factor == kTauStepBound) {
    p.sampling_at_bound = p.sampling;
    return;
  }
  p.sampling_at_bound = measure_sampling(t_s, kTauStepBound);
  p.sampling_at_bound.non_finite -= separators;
}

/// Appends one rate stream's t_s and rate_dps (gyro/rate_log.h's reader)
/// to `t_s` and `rate_dps`; its "# interval_us", if any, goes to
/// `interval_us`. `bytes_left` (this file's size and the later files') sizes
/// the arrays after the first batch, so that they never grow by a copy: a
/// reserved but unwritten capacity costs no memory.
Result<void> read_rate_csv(const std::string& path, std::uintmax_t bytes_left, std::vector<double>& t_s,
                           std::vector<double>& rate_dps, std::optional<double>& interval_us,
                           std::vector<std::string>& warnings) {
  auto reader = RateLogReader::open(path);
  if (!reader) return std::move(reader).error();
  interval_us = reader->interval_us();
  // The first batch gives the bytes per row.
  auto batch = reader->next_batch();
  if (!batch) return std::move(batch).error();
  if (!batch->empty()) {
    // The rows to come at this batch's bytes per row, one eighth more.
    const double per_row =
        static_cast<double>(reader->bytes_read()) / static_cast<double>(reader->rows_read());
    const auto left = static_cast<double>(bytes_left) - static_cast<double>(reader->bytes_read());
    const auto rows =
        t_s.size() + batch->size() + static_cast<std::size_t>(std::max(0.0, left / per_row * 1.125)) + 64;
    t_s.reserve(rows);
    rate_dps.reserve(rows);
    detail::advise_huge_pages(t_s.data(), t_s.capacity() * sizeof(double));
    detail::advise_huge_pages(rate_dps.data(), rate_dps.capacity() * sizeof(double));
    for (const RateRow& row : *batch) {
      t_s.push_back(row.t_s);
      rate_dps.push_back(row.rate_dps);
    }
  }
  if (auto r = reader->append_rest(t_s, rate_dps); !r) return r.error();
  for (const std::string& w : reader->warnings()) warnings.push_back(w);
  return {};
}

/// The sizes of `files` from `first` on (0 for one that cannot be told: its
/// read then says why).
std::uintmax_t bytes_from(std::span<const std::string> files, std::size_t first) {
  std::uintmax_t sum = 0;
  for (std::size_t i = first; i < files.size(); ++i) {
    std::error_code ec;
    const std::uintmax_t n = std::filesystem::file_size(files[i], ec);
    if (!ec) sum += n;
  }
  return sum;
}

/// The tail of pooling rate recordings into `p`, whose values[0] holds the
/// pooled rate: the time steps of `all_t` (the pooled t_s, a NaN between
/// two of the `count` recordings) measured, tau0 found (`source` names the
/// recordings when there is none) and the gaps split in place, or t_s kept.
Result<void> finish_pooled_rates(StillSeries& p, std::vector<double>& all_t,
                                 std::span<const std::optional<double>> intervals_us, std::size_t count,
                                 const StillSeriesOptions& options, std::string_view source) {
  measure_steps(p, all_t, count - 1, options.gap_factor);
  // tau0: the upper median of the increasing steps within files (NaN when
  // there is none), the one the sampling statistics hold, or the device's
  // stated interval (gyro/rate_series.h).
  p.rate_tau0_s = rate_tau0_s(p.sampling.median_step_s, intervals_us);
  if (!(p.rate_tau0_s > 0.0)) {
    return make_error(Errc::too_few_points,
                      fmt::format("{}: not enough data: need at least 2 increasing timestamps", source));
  }
  p.file_boundaries = count - 1;
  if (options.keep_rate_times) {  // resampled later: the bins, not the steps, make the gaps
    p.t_s = std::move(all_t);
    return {};
  }
  // Every step increasing and the smallest and largest inside the split's
  // window: no step is a gap (a device clock's stream), so the pass that
  // looks for them is not needed.
  const SamplingStats& s = p.sampling;
  const double low = p.rate_tau0_s / options.gap_factor, high = p.rate_tau0_s * options.gap_factor;
  if (s.non_increasing == 0 && s.min_step_s >= low && s.max_step_s <= high) return {};
  p.rate_time_gaps = split_pooled_at_gaps(all_t, p.values[0], p.rate_tau0_s, options.gap_factor);
  return {};
}

/// Our rate streams into `p`: every file read straight into the pooled t_s
/// and rate (a NaN in both between files), the time steps measured, tau0
/// found and the gaps split in place, so the process holds the two arrays
/// and nothing else of their size (t_s is freed unless kept).
Result<void> read_rate_streams(std::span<const std::string> files, const StillSeriesOptions& options,
                               StillSeries& p) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> all_t;  // the files' t_s, a NaN between two files
  p.values.assign(1, {});
  std::vector<double>& rate = p.values[0];
  std::vector<std::optional<double>> intervals_us(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (i > 0) {
      all_t.push_back(kNaN);
      rate.push_back(kNaN);
    }
    if (auto r = read_rate_csv(files[i], bytes_from(files, i), all_t, rate, intervals_us[i], p.warnings); !r)
      return r.error();
  }
  return finish_pooled_rates(p, all_t, intervals_us, files.size(), options, name_list(files));
}

}  // namespace

Result<StillSeries> read_still_series(std::span<const std::string> files, const StillSeriesOptions& options) {
  const double gap_factor = options.gap_factor;
  const bool keep_rate_times = options.keep_rate_times;
  if (files.empty()) return make_error(Errc::invalid_argument, "no file to read");
  StillSeries p;
  std::optional<RecordingLayout> layout = options.layout;
  std::vector<bool> other;  // per file: neither of our formats (its read fails: say what to do)
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<RecordingHead> heads;
  for (const std::string& f : files) {
    auto h = read_recording_head(f);
    if (!h) return std::move(h).error();
    heads.push_back(std::move(*h));
  }
  const bool all_imu = std::all_of(
      heads.begin(), heads.end(), [](const RecordingHead& h) { return h.kind == RecordingKind::imu_stream; });
  if (!layout) {
    // Another logger's file is read as a run log (its read then says what to type).
    auto group = [](RecordingKind k) { return k == RecordingKind::other ? RecordingKind::run_log : k; };
    auto name = [](RecordingKind k) {
      return k == RecordingKind::imu_stream    ? "an IMU stream"
             : k == RecordingKind::rate_stream ? "a rate stream"
                                               : "a run log";
    };
    for (std::size_t i = 1; i < heads.size(); ++i) {
      if (group(heads[i].kind) != group(heads[0].kind)) {
        return make_error(Errc::invalid_argument,
                          fmt::format("{} is {} but {} is {}: give files of one kind", files[i],
                                      name(group(heads[i].kind)), files[0], name(group(heads[0].kind))));
      }
    }
    for (const RecordingHead& h : heads) other.push_back(h.kind == RecordingKind::other);
    if (all_imu) {
      auto l = imu_gyro_layout(files.front(), heads.front());
      if (!l) return std::move(l).error();
      layout = std::move(*l);
      for (const std::string& c : heads.front().columns) {
        for (const ImuChannel a : {ImuChannel::ax, ImuChannel::ay, ImuChannel::az}) {
          if (c != column_name(a)) continue;
          p.accel_columns += (p.accel_columns.empty() ? "" : ", ") + c;
          if (options.imu_accel) layout->rate_columns.push_back(c);
        }
      }
    } else {
      p.kind = heads.front().kind == RecordingKind::rate_stream ? StillInput::rate : StillInput::angle;
    }
  }
  if (layout) p.kind = StillInput::rate;
  p.layout = layout;
  p.imu = all_imu;
  // An IMU stream's files with a temp_c column: the die temperature, read
  // with the rates.
  std::vector<bool> with_temperature(files.size(), false);
  if (all_imu) {
    const std::string column(column_name(ImuChannel::temp));
    for (std::size_t i = 0; i < files.size(); ++i) {
      const auto& cols = heads[i].columns;
      with_temperature[i] = std::find(cols.begin(), cols.end(), column) != cols.end();
      if (with_temperature[i] && !p.temperature) p.temperature.emplace().column = column;
    }
  }
  if (p.kind == StillInput::angle) {
    p.values.resize(1);
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (i > 0) {  // a NaN ends the previous file's segment
        p.t_s.push_back(kNaN);
        p.values[0].push_back(kNaN);
        ++p.file_boundaries;
      }
      if (auto r = read_angle_log(files[i], p); !r) {
        if (!other[i]) return r.error();
        return make_error(
            r.error().code,
            r.error().message +
                "; this is neither a run log (yaw_deg) nor a rate stream (rate_dps): for another "
                "logger's recording name its columns with --time-column and --rate-column (and "
                "their units with --time-unit and --rate-unit)");
      }
    }
    measure_steps(p, p.t_s, p.file_boundaries, gap_factor);
    return p;
  }
  if (!layout) {  // our rate streams
    if (auto r = read_rate_streams(files, options, p); !r) return r.error();
    return p;
  }
  std::vector<std::vector<double>> times(files.size());
  std::vector<std::vector<std::vector<double>>> rates(files.size());  // file, column, sample
  std::vector<std::optional<double>> intervals_us(files.size());      // other loggers state none
  if (all_imu) {
    for (std::size_t i = 0; i < files.size(); ++i) intervals_us[i] = heads[i].interval_us;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    TemperatureSummary* temperature = with_temperature[i] ? &*p.temperature : nullptr;
    if (auto r = read_recording(files[i], *layout, times[i], rates[i], p.warnings, temperature); !r)
      return r.error();
  }
  {
    std::vector<double> all_t;  // the files' t_s, a NaN between two files
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (i > 0) all_t.push_back(kNaN);
      all_t.insert(all_t.end(), times[i].begin(), times[i].end());
    }
    measure_steps(p, all_t, times.size() - 1, gap_factor);
    if (keep_rate_times) p.t_s = std::move(all_t);
  }
  // tau0: the upper median of the increasing steps within files (NaN when
  // there is none), the one the sampling statistics hold, or the device's
  // stated interval (gyro/rate_series.h).
  p.rate_tau0_s = rate_tau0_s(p.sampling.median_step_s, intervals_us);
  if (!(p.rate_tau0_s > 0.0)) {
    return make_error(
        Errc::too_few_points,
        fmt::format("{}: not enough data: need at least 2 increasing timestamps", name_list(files)));
  }
  // The same time gaps split every column: the gaps are counted once.
  const std::size_t columns = rates[0].size();
  p.values.resize(columns);
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (i > 0) {
      for (auto& v : p.values) v.push_back(kNaN);
      ++p.file_boundaries;
    }
    for (std::size_t k = 0; k < columns; ++k) {
      if (keep_rate_times) {  // resampled later: the bins, not the steps, make the gaps
        p.values[k].insert(p.values[k].end(), rates[i][k].begin(), rates[i][k].end());
        continue;
      }
      const std::size_t gaps =
          append_split_at_gaps(times[i], rates[i][k], p.rate_tau0_s, gap_factor, p.values[k]);
      if (k == 0) p.rate_time_gaps += gaps;
    }
  }
  return p;
}

Result<StillSeries> pool_rate_recordings(std::span<const RateRecording> recordings,
                                         const StillSeriesOptions& options, std::string_view source) {
  if (recordings.empty()) return make_error(Errc::invalid_argument, fmt::format("{}: no recording", source));
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  StillSeries p;
  p.kind = StillInput::rate;
  p.values.assign(1, {});
  std::vector<double>& rate = p.values[0];
  std::vector<double> all_t;
  std::vector<std::optional<double>> intervals_us;
  for (std::size_t i = 0; i < recordings.size(); ++i) {
    const RateRecording& r = recordings[i];
    if (r.t_s.size() != r.rate_dps.size()) {
      return make_error(Errc::invalid_argument, fmt::format("{}: recording {} has {} timestamps but {} rates",
                                                            source, i + 1, r.t_s.size(), r.rate_dps.size()));
    }
    if (i > 0) {
      all_t.push_back(kNaN);
      rate.push_back(kNaN);
    }
    all_t.insert(all_t.end(), r.t_s.begin(), r.t_s.end());
    rate.insert(rate.end(), r.rate_dps.begin(), r.rate_dps.end());
    intervals_us.push_back(r.interval_us);
  }
  if (auto f = finish_pooled_rates(p, all_t, intervals_us, recordings.size(), options, source); !f)
    return f.error();
  return p;
}

}  // namespace gyro
