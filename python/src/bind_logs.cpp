// Bindings of the run log, the rate stream, the line fit and the campaign
// (gyro/log.h, gyro/rate_log.h, gyro/fit.h, gyro/run_fit.h,
// gyro/aggregate.h, gyro/campaign.h).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "gyro/aggregate.h"
#include "gyro/calibration_stillness.h"
#include "gyro/campaign.h"
#include "gyro/fit.h"
#include "gyro/log.h"
#include "gyro/rate_log.h"
#include "gyro/recording_reader.h"
#include "gyro/run_fit.h"

namespace gyrodrift {
namespace {

py::dict metadata_dict(const gyro::LogInfo& info) {
  py::dict d;  // insertion-ordered: file order
  for (const auto& [key, value] : info.metadata) d[to_str(key)] = to_str(value);
  return d;
}

py::list str_list(const std::vector<std::string>& items) {
  py::list l;
  for (const std::string& s : items) l.append(to_str(s));
  return l;
}

/// The rows of a reader, gathered into two vectors without the GIL.
template <typename Reader, typename Row, typename Get>
gyro::Result<void> gather(Reader& reader, std::vector<double>& t, std::vector<double>& v, Get get) {
  for (;;) {
    auto batch = reader.next_batch();
    if (!batch) return batch.error();
    if (batch->empty()) return {};
    for (const Row& row : *batch) {
      t.push_back(row.t_s);
      v.push_back(get(row));
    }
  }
}

/// Every batch of a recording reader into `t` (when given) and one vector
/// per rate column, without the GIL held by the caller.
gyro::Result<void> gather_recording(gyro::RecordingReader& reader, std::vector<double>* t,
                                    std::vector<std::vector<double>>& values) {
  for (;;) {
    auto batch = reader.next_batch();
    if (!batch) return batch.error();
    if (batch->rows() == 0) return {};
    if (t) t->insert(t->end(), batch->t_s.begin(), batch->t_s.end());
    for (std::size_t k = 0; k < batch->columns; ++k) {
      for (std::size_t i = 0; i < batch->rows(); ++i) values[k].push_back(batch->rate_dps(i, k));
    }
  }
}

/// The log's columns other than t_s and yaw_deg (seq, t_dev_s, ...), read
/// with libgyro's recording reader (LogReader reads only those two): one
/// array per name, in header order. A column that is not all numbers, or a
/// row count that differs from LogReader's, leaves them out with a warning
/// (the log itself is good).
py::dict other_columns(const std::filesystem::path& path, const gyro::LogInfo& info, std::size_t rows,
                       py::list& warnings) {
  gyro::RecordingLayout layout;
  layout.rate_columns.clear();
  for (const std::string& c : info.columns) {
    if (c != "t_s" && c != "yaw_deg") layout.rate_columns.push_back(c);
  }
  py::dict out;
  if (layout.rate_columns.empty()) return out;
  std::vector<std::vector<double>> values(layout.rate_columns.size());
  gyro::Result<void> read;
  {
    py::gil_scoped_release unlocked;
    auto reader = gyro::RecordingReader::open(path, layout);
    read = reader ? gather_recording(*reader, nullptr, values) : gyro::Result<void>(reader.error());
  }
  if (!read) {
    warnings.append(to_str("other columns not read: " + read.error().message));
    return out;
  }
  if (values.front().size() != rows) {
    warnings.append(to_str("other columns not read: their rows do not line up with t_s and yaw_deg"));
    return out;
  }
  for (std::size_t k = 0; k < values.size(); ++k)
    out[to_str(layout.rate_columns[k])] = to_numpy(std::move(values[k]));
  return out;
}

py::dict read_log(const std::filesystem::path& path) {
  auto reader = gyro::LogReader::open(path);
  if (!reader) raise(reader.error());
  std::vector<double> t, yaw;
  gyro::Result<void> read;
  {
    py::gil_scoped_release unlocked;
    read = gather<gyro::LogReader, gyro::LogRow>(*reader, t, yaw,
                                                 [](const gyro::LogRow& r) { return r.yaw_deg; });
  }
  if (!read) raise(read.error());
  const gyro::LogInfo& info = reader->info();
  py::dict d;
  d["source"] = to_str(info.source);
  d["samples"] = info.samples;
  d["round"] = info.round;
  d["metadata"] = metadata_dict(info);
  d["columns"] = str_list(info.columns);
  py::list warnings = str_list(reader->warnings());
  d["other_columns"] = other_columns(path, info, t.size(), warnings);
  d["warnings"] = warnings;
  d["t_s"] = to_numpy(std::move(t));
  d["yaw_deg"] = to_numpy(std::move(yaw));
  return d;
}

py::dict read_recording(const std::filesystem::path& path, const std::vector<std::string>& rate_columns,
                        const std::string& time_column, const std::string& time_unit,
                        const std::string& rate_unit) {
  gyro::RecordingLayout layout;
  layout.time_column = time_column;
  layout.rate_columns = rate_columns;
  auto tu = gyro::parse_time_unit(time_unit);
  if (!tu) raise(tu.error());
  layout.time_unit = *tu;
  auto ru = gyro::parse_rate_unit(rate_unit);
  if (!ru) raise(ru.error());
  layout.rate_unit = *ru;
  auto reader = gyro::RecordingReader::open(path, layout);
  if (!reader) raise(reader.error());
  std::vector<double> t;
  std::vector<std::vector<double>> values(layout.rate_columns.size());
  gyro::Result<void> read;
  {
    py::gil_scoped_release unlocked;
    read = gather_recording(*reader, &t, values);
  }
  if (!read) raise(read.error());
  py::dict d;
  d["source"] = to_str(reader->info().source);
  d["columns"] = str_list(reader->info().columns);
  d["warnings"] = str_list(reader->warnings());
  d["t_s"] = to_numpy(std::move(t));
  py::dict rates;
  for (std::size_t k = 0; k < values.size(); ++k)
    rates[to_str(layout.rate_columns[k])] = to_numpy(std::move(values[k]));
  d["rate_dps"] = rates;
  return d;
}

py::dict read_rate_stream(const std::filesystem::path& path) {
  auto reader = gyro::RateLogReader::open(path);
  if (!reader) raise(reader.error());
  std::vector<double> t, rate;
  gyro::Result<void> read;
  {
    py::gil_scoped_release unlocked;
    read = gather<gyro::RateLogReader, gyro::RateRow>(*reader, t, rate,
                                                      [](const gyro::RateRow& r) { return r.rate_dps; });
  }
  if (!read) raise(read.error());
  const gyro::LogInfo& info = reader->info();
  py::dict d;
  d["source"] = to_str(info.source);
  d["metadata"] = metadata_dict(info);
  d["columns"] = str_list(info.columns);
  d["warnings"] = str_list(reader->warnings());
  if (auto us = reader->interval_us()) {
    d["interval_us"] = *us;
  } else {
    d["interval_us"] = py::none();
  }
  d["t_s"] = to_numpy(std::move(t));
  d["rate_dps"] = to_numpy(std::move(rate));
  return d;
}

py::dict line_dict(const gyro::LinearFit& f) {
  py::dict d;
  d["intercept"] = f.intercept;
  d["slope"] = f.slope;
  d["r2"] = f.r2;
  d["points"] = f.points;
  return d;
}

py::dict fit_line(py::object t_obj, py::object y_obj) {
  DoubleArray t(t_obj, "t");
  DoubleArray y(y_obj, "y");
  gyro::Result<gyro::LinearFit> fit = gyro::make_error(gyro::Errc::invalid_argument, "");
  {
    py::gil_scoped_release unlocked;
    fit = gyro::fit_line(t.span(), y.span());
  }
  if (!fit) raise(fit.error());
  return line_dict(*fit);
}

py::dict fit_run(const std::filesystem::path& path, double target_deg) {
  gyro::RunFitOptions opt;
  opt.target_deg = target_deg;
  gyro::Result<gyro::RunLogFit> fit = gyro::make_error(gyro::Errc::invalid_argument, "");
  {
    py::gil_scoped_release unlocked;
    fit = gyro::fit_run_log(path, opt);
  }
  if (!fit) raise(fit.error());
  py::dict d = line_dict(fit->line);
  d["samples"] = fit->info.samples;
  d["round"] = fit->info.round;
  d["source"] = to_str(fit->info.source);
  d["metadata"] = metadata_dict(fit->info);
  d["warnings"] = str_list(fit->warnings);
  return d;
}

/// A run from a mapping with samples, round, intercept, slope, r2 and
/// optionally points and source (what fit_run returns).
gyro::RunFit run_from(py::handle item, std::size_t index) {
  if (!py::isinstance<py::dict>(item) && !py::hasattr(item, "keys"))
    raise_invalid("runs[" + std::to_string(index) + "]: expected a mapping like fit_run's result, got " +
                  std::string(py::str(py::type::of(item).attr("__name__"))));
  auto need = [&](const char* key) -> py::object {
    if (!item.contains(key))
      raise_invalid("runs[" + std::to_string(index) + "]: missing key '" + key +
                    "' (needs samples, round, intercept, slope, r2)");
    return item[key];
  };
  gyro::RunFit r;
  try {
    r.samples = need("samples").cast<int>();
    r.round = need("round").cast<int>();
    r.intercept_deg = need("intercept").cast<double>();
    r.slope_dps = need("slope").cast<double>();
    r.r2 = need("r2").cast<double>();
    if (item.contains("points") && !item["points"].is_none()) r.points = item["points"].cast<std::uint64_t>();
  } catch (py::cast_error&) {
    raise_invalid("runs[" + std::to_string(index) +
                  "]: samples and round must be integers, intercept, slope and r2 numbers");
  }
  if (item.contains("source") && !item["source"].is_none()) {
    r.source = py::str(item["source"]).cast<std::string>();
  } else {
    r.source = "runs[" + std::to_string(index) + "]";
  }
  return r;
}

py::dict coefficients_dict(const gyro::Coefficients& c) {
  py::dict d;
  d["intercept"] = c.intercept_deg;
  d["slope"] = c.slope_dps;
  d["r2"] = c.r2;
  return d;
}

/// A run's calibration stillness as gyro-report reads it: its own
/// "stillness_sd_dps" (a number or None), else its metadata's
/// `# stillness_sd_dps:` (fit_run's "metadata"); none when neither is a number.
std::optional<double> stillness_of(py::handle item, std::size_t index) {
  if (item.contains("stillness_sd_dps")) {
    const py::object v = item["stillness_sd_dps"];
    if (v.is_none()) return std::nullopt;
    try {
      return v.cast<double>();
    } catch (py::cast_error&) {
      raise_invalid("runs[" + std::to_string(index) + "]: stillness_sd_dps must be a number or None");
    }
  }
  if (item.contains("metadata")) {
    const py::object md = item["metadata"];
    if (py::hasattr(md, "get")) {
      const py::object v = md.attr("get")("stillness_sd_dps");
      if (py::isinstance<py::str>(v)) return gyro::parse_log_number(v.cast<std::string>());
    }
  }
  return std::nullopt;
}

py::dict aggregate(py::iterable runs_obj) {
  std::vector<gyro::RunFit> runs;
  std::vector<gyro::RunStillness> stillness;
  std::set<std::string> labels;  // sources made up for runs without one: not in the output
  for (py::handle item : runs_obj) {
    const bool has_source = item.contains("source") && !item["source"].is_none();
    runs.push_back(run_from(item, runs.size()));
    if (!has_source) labels.insert(runs.back().source);
    const gyro::RunFit& r = runs.back();
    stillness.push_back(
        gyro::RunStillness{r.samples, r.round, r.source, stillness_of(item, runs.size() - 1)});
  }
  auto campaign = gyro::build_campaign(runs);
  if (!campaign) raise(campaign.error());
  // gyro-report's stillness keys, only when some run has a stillness.
  const gyro::StillnessReview review = gyro::review_stillness(stillness);
  auto or_none = [](const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::none(); };
  // The JSON contract of docs/formats.md: the same keys, the same nesting.
  py::list conditions;
  for (const gyro::Condition& c : campaign->conditions) {
    py::dict cd;
    cd["samples"] = c.samples;
    py::list rl;
    for (const gyro::RunFit& r : c.runs) {
      py::dict rd;
      rd["round"] = r.round;
      if (r.points) rd["points"] = *r.points;
      rd["intercept"] = r.intercept_deg;
      rd["slope"] = r.slope_dps;
      rd["r2"] = r.r2;
      if (!labels.contains(r.source)) rd["source"] = to_str(r.source);
      if (review.any_stillness) {
        const gyro::StillnessVerdict* v = review.find(c.samples, r.round);
        rd["stillness_sd_dps"] = or_none(v ? v->sd_dps : std::nullopt);
        rd["stillness_ratio"] = or_none(v ? v->ratio : std::nullopt);
        rd["moving_calibration"] = v != nullptr && v->flagged;
      }
      rl.append(rd);
    }
    cd["runs"] = rl;
    cd["average"] = coefficients_dict(c.average);
    if (c.standard_error) {
      cd["standard_error"] = coefficients_dict(*c.standard_error);
    } else {
      cd["standard_error"] = py::none();
    }
    cd["max_slope"] = c.max_slope_dps;
    conditions.append(cd);
  }
  py::dict d;
  d["conditions"] = conditions;
  if (campaign->reduction) {
    py::dict red;
    red["from_samples"] = campaign->reduction->from_samples;
    red["to_samples"] = campaign->reduction->to_samples;
    red["average_slope_percent"] = campaign->reduction->average_slope_percent;
    red["max_slope_percent"] = campaign->reduction->max_slope_percent;
    d["reduction"] = red;
  }
  if (review.any_stillness) {
    py::list flagged;
    for (const gyro::StillnessVerdict* v : review.flagged()) {
      py::dict f;
      f["samples"] = v->samples;
      f["round"] = v->round;
      flagged.append(f);
    }
    py::dict st;
    // As gyro-report's JSON writes it: a whole number as an integer (3, not 3.0).
    if (std::floor(gyro::kStillnessRatio) == gyro::kStillnessRatio) {
      st["ratio_threshold"] = static_cast<long>(gyro::kStillnessRatio);
    } else {
      st["ratio_threshold"] = gyro::kStillnessRatio;
    }
    st["min_samples"] = gyro::kStillnessMinSamples;
    st["rule"] = gyro::stillness_rule_text();
    st["flagged"] = flagged;
    d["stillness"] = st;
  }
  return d;
}

py::dict summarize(py::object values_obj) {
  DoubleArray values(values_obj, "values");
  auto s = gyro::summarize(values.span());
  if (!s) raise(s.error());
  py::dict d;
  d["count"] = s->count;
  d["mean"] = s->mean;
  d["sample_sd"] = s->sample_sd ? py::object(py::float_(*s->sample_sd)) : py::none();
  d["standard_error"] = s->standard_error ? py::object(py::float_(*s->standard_error)) : py::none();
  d["min"] = s->min;
  d["max"] = s->max;
  return d;
}

}  // namespace

void bind_logs(py::module_& m) {
  m.def("read_log", &read_log, py::arg("path"),
        R"(Reads a run log (docs/formats.md) into numpy arrays.

Returns a dict: ``t_s`` and ``yaw_deg`` (float64 arrays, one value per row),
``samples`` and ``round`` (ints), ``metadata`` (every ``# key: value`` line,
in file order, values as strings), ``columns`` (the header row),
``warnings`` (e.g. a last line cut short, dropped; each naming file:line),
``source`` (the path as given) and ``other_columns``: a dict of float64
arrays, one per other column of the header (``seq``, ``t_dev_s``, ...), in
header order (left out, with a warning, when such a column is not all
numbers).

Raises IoError (cannot open), ParseError (file:line, the column and what
was found), MissingMetadata (no samples/round, no t_s/yaw_deg column).)");
  m.def("read_rate_stream", &read_rate_stream, py::arg("path"),
        R"(Reads a rate stream file (``gyro-capture stream``; or another logger's
CSV with the columns t_s and rate_dps) into numpy arrays.

Returns a dict: ``t_s``, ``rate_dps`` (float64 arrays; NaN marks a lost
slot), ``interval_us`` (float, or None when the file does not say),
``metadata``, ``columns``, ``warnings``, ``source``.

Raises IoError, ParseError (file:line), MissingMetadata (no t_s or rate_dps).)");
  m.def("read_recording", &read_recording, py::arg("path"), py::arg("rate_columns"),
        py::arg("time_column") = "t_s", py::arg("time_unit") = "s", py::arg("rate_unit") = "deg/s",
        R"(Reads another logger's recording (an Arduino logger, a phone app, a ROS
dump) as ``gyro-report allan --time-column ... --rate-column ...`` does, with
libgyro's reader (gyro/recording_reader.h): a header row, ``#`` comments,
the delimiter found in the header (comma, semicolon, tab or blanks).

rate_columns: the rate columns' names (a list); time_column its name;
time_unit ``s``, ``ms``, ``us`` or ``ns`` (from any epoch: the first stamp is
subtracted before rounding, so Unix ns stay exact); rate_unit ``deg/s``,
``rad/s`` or ``lsb:SCALE`` (LSB per deg/s, e.g. ``lsb:131``).

Returns a dict: ``t_s`` (float64, seconds since the first stamp),
``rate_dps`` (a dict of float64 arrays in deg/s, one per rate column, in the
order asked; NaN for ``nan``), ``columns`` (the header row), ``warnings``,
``source``.

Raises InvalidArgument (a bad unit, no rate column, a name twice),
IoError, MissingMetadata (file:1: a column that is not there, naming the
columns that are), ParseError (file:line: a field that is not a number, a
clock stepping backwards).)");
  m.def("fit_line", &fit_line, py::arg("t"), py::arg("y"),
        R"(Ordinary least squares of y on t: ``y ~ intercept + slope * t``.

t and y are 1-D arrays of the same length (a C-contiguous float64 array is
read in place; anything else is converted once to float64). Returns a
dict ``intercept``, ``slope``, ``r2`` (1 when every y is equal) and
``points``. libgyro's blocked, centred two-pass sums: accurate with large t
and many points.

Raises TooFewPoints (< 2 points), RankDeficient (every t equal),
InvalidArgument (lengths differ, a NaN or infinite value, not numbers, not 1-D).)");
  m.def("fit_run", &fit_run, py::arg("path"), py::arg("target_deg") = 0.0,
        R"(The drift fit of one run log, as gyro-report makes it.

Streams the log (O(1) memory, the GIL released) and fits the drift error
``|yaw_deg - target_deg|`` against t_s. Returns a dict with ``samples``,
``round``, ``intercept`` (deg), ``slope`` (deg/s), ``r2``, ``points``,
``source``, ``metadata`` and ``warnings``: what aggregate() takes.

Raises as read_log, and TooFewPoints for a log with fewer than 2 rows.)");
  m.def("aggregate", &aggregate, py::arg("runs"),
        R"(Groups runs by N and aggregates them: the paper's Tables 3-7.

``runs`` is an iterable of mappings with ``samples``, ``round``,
``intercept``, ``slope``, ``r2`` and optionally ``points`` and ``source``
(fit_run's results). Returns the structure of gyro-report's JSON report
(docs/formats.md): ``conditions`` sorted by N, each with ``samples``,
``runs`` (sorted by round), ``average`` and ``standard_error`` (None with
one run) of intercept, slope and r2, and ``max_slope``; and ``reduction``
(from_samples, to_samples, average_slope_percent, max_slope_percent),
absent with one condition. When some run has a calibration stillness (its
``stillness_sd_dps``, or its metadata's, as fit_run gives it), every run
also has ``stillness_sd_dps``, ``stillness_ratio`` and
``moving_calibration`` and there is a ``stillness`` dict (ratio_threshold,
min_samples, rule, flagged), as in gyro-report's JSON: a run whose
stillness is >= 3 x the median of its N's other runs is flagged, never
dropped.

Raises TooFewPoints (no runs), InvalidArgument (samples or round < 1, a
non-finite coefficient, a missing key), DuplicateRun (two runs with the
same samples and round; the message names both sources).)");
  m.def("summarize", &summarize, py::arg("values"),
        R"(count, mean, sample_sd (n - 1), standard_error, min and max of a
1-D array (sample_sd and standard_error are None for one value).

Raises TooFewPoints (empty), InvalidArgument (NaN or infinite values).)");
}

}  // namespace gyrodrift
