// gyro-report allan's results (see allan_column.h).
#include "allan_column.h"

#include <fmt/format.h>

namespace gyro::report {

namespace {

std::vector<AxisFit> axes_of_kind(const std::vector<ColumnResult>& results, bool accel) {
  std::vector<AxisFit> out;
  for (const ColumnResult& r : results)
    if (r.accel == accel) out.push_back({r.name, &r.curve, &r.fit, r.report.check.reliable});
  return out;
}

}  // namespace

SplitSummary summarise_split(const AllanCurve& c, const PooledSeries& p) {
  SplitSummary s;
  s.segments = c.segments;
  s.file_boundaries = p.file_boundaries;
  s.short_segments = c.short_segments;
  if (p.resample) {
    // The NaN entries of the bins: runs of empty bins, and restarts at the
    // file boundaries (or where a file's clock went back or was NaN).
    const std::size_t restarts = p.resample->grids > 0 ? p.resample->grids - 1 : 0;
    s.time_gaps = p.resample->gaps + (restarts > p.file_boundaries ? restarts - p.file_boundaries : 0);
  } else if (p.kind == StillInput::angle) {
    s.time_gaps = c.time_gaps;
    s.non_finite = c.non_finite >= p.file_boundaries ? c.non_finite - p.file_boundaries : 0;
  } else {
    s.time_gaps = p.rate_time_gaps;
    const std::size_t separators = p.file_boundaries + p.rate_time_gaps;
    s.non_finite = c.non_finite >= separators ? c.non_finite - separators : 0;
  }
  if (s.time_gaps > 0 || s.non_finite > 0 || s.file_boundaries > 0) {
    std::vector<std::string> why;
    if (s.time_gaps > 0) why.push_back(fmt::format("{} time gap(s)", s.time_gaps));
    if (s.non_finite > 0) why.push_back(fmt::format("{} NaN value(s), dropped", s.non_finite));
    if (s.file_boundaries > 0) why.push_back(fmt::format("{} file boundary(ies)", s.file_boundaries));
    std::string text;
    for (std::size_t i = 0; i < why.size(); ++i)
      text += (i == 0 ? "" : i + 1 == why.size() ? " and " : ", ") + why[i];
    s.notes.push_back(
        fmt::format("the series was split into {} segment(s) at {}; each segment is used on its "
                    "own and the results pooled (nothing spans a gap)",
                    c.segments, text));
  }
  if (c.short_segments > 0) {
    s.notes.push_back(
        fmt::format("{} segment(s) too short to use (fewer than 3 points) were ignored", c.short_segments));
  }
  return s;
}

std::vector<AxisFit> gyro_axes(const std::vector<ColumnResult>& results) {
  return axes_of_kind(results, false);
}

std::vector<AxisFit> accel_axes(const std::vector<ColumnResult>& results) {
  return axes_of_kind(results, true);
}

}  // namespace gyro::report
