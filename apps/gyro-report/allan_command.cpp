// gyro-report allan (see allan_command.h).
#include "allan_command.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "allan_fit_window.h"
#include "allan_imu.h"
#include "allan_sampling_text.h"
#include "gyro/accel_noise_terms.h"
#include "gyro/allan.h"
#include "gyro/allan_noise_from_fit.h"
#include "gyro/log.h"
#include "gyro/noise_term_names.h"
#include "gyro/noise_terms.h"
#include "gyro/recording_reader.h"
#include "gyro/resample.h"
#include "gyro/sampling.h"
#include "gyro/still_series.h"
#include "gyro/text_escape.h"
#include "gyro_apps/comma_list.h"
#include "json_output.h"
#include "plot_renderer.h"
#include "report.h"
#include "subcommand_util.h"

namespace gyro::report {
namespace {

constexpr const char* kAllanHelp = R"(gyro-report allan: overlapping Allan deviation of a still recording.

Keep the sensor perfectly still (on a table, away from fans and footsteps)
and record for a long time: the longest tau shown is a quarter of the
recording, so an hour of data reaches about 15 minutes.

FILE is either
  - a run log (docs/formats.md, what gyro-capture writes): the yaw angle
    yaw_deg is used directly as the Allan "phase" data; tau0 is the median
    step of t_s, and a step outside [tau0/G, tau0*G] (G = --gap-factor)
    splits the series;
  - a raw rate stream: a CSV with a header row naming the columns t_s
    (seconds) and rate_dps (deg/s), any order, other columns ignored, '#'
    lines before the header skipped, a value 'nan' allowed (it is dropped and
    splits the series). That is what 'gyro-capture stream' records from the
    firmware's raw rate stream (docs/formats.md); its '# interval_us: N'
    line, when every file has the same one, is tau0 exactly (else the
    median step of t_s). Files from another logger or a simulation work too;
  - an IMU stream ('gyro-capture stream --channels gx,gy,gz,...', first line
    '# gyro-drift imu stream v1', docs/formats.md): every gyro column it has
    (gx_dps, gy_dps, gz_dps, deg/s) against t_s, a table, terms and curve
    per axis as several --rate-column give, then each term's mean over the
    axes; with a temp_c column, the die temperature over the record (first,
    last, min, max, mean; lost slots skipped). --rate-column picks among its
    columns. Its accelerometer columns (ax_g, ay_g, az_g, in g) get the
    same curve and fit, their terms in the units users quote (velocity
    random walk in m/s/sqrt(h) and ug/sqrt(Hz), bias instability in ug,
    acceleration random walk in m/s^3/sqrt(Hz) = m/s^2/sqrt(s), with
    g0 = 9.80665 m/s^2) and their own mean over the axes.
The kind is told by the first line (the IMU stream's) and the header row
(rate_dps present = rate stream). Several files of one kind are pooled into
one curve, each file a segment of its own.

Another logger's recording (an Arduino or phone logger, a ROS dump): name its
columns and units, and every FILE is read as one (any of these options
switches to it; the others then take their defaults):
  --time-column NAME   the time column (default t_s); its timestamps may
                       count from any epoch (a Unix time): the first one is
                       subtracted before anything is rounded
  --time-unit U        s, ms, us or ns (default s)
  --rate-column NAMES  one or more rate columns, comma-separated (gx,gy,gz):
                       a table, a set of terms and a curve per column
  --rate-unit U        deg/s, rad/s or lsb:SCALE with SCALE in LSB per deg/s
                       (lsb:131 for an MPU6050 at +-250 deg/s; default deg/s)
The header row is required; '#' lines are comments; the delimiter is found in
the header row (comma, semicolon, tab or runs of blanks); 'nan' is a lost
sample. A column that is not there, a field that is not a number, a row with
the wrong number of fields and a clock that steps backwards are errors naming
file:line. With several rate columns, --json holds the shared members at the
top and one object per column under "columns" (docs/allan.md). The time
steps below are those of the --time-column.

Before any curve, the time steps of t_s are measured and printed on stderr
(unless -q; in --json under "sampling"): the median step, the 1st and 99th
percentile, the share outside the gap window [tau0/G, tau0*G], the segments
the window leaves and the longest one (seconds and samples). Irregular
timestamps (a logger reading in bursts) fail with that block, the reason and
the remedy (bin the data with '--resample S', S suggested from the steps, or
record with 'gyro-capture stream'), exit 1: when the segments are too short
for the curve, and, whatever --gap-factor says, when the steps the window
accepts stray from tau0 by more than a factor 1.5 (their 1st or 99th
percentile outside [tau0/1.5, tau0*1.5]), since every accepted step counts as
tau0 exactly.

--resample S puts the series on a uniform grid of S seconds from the first
timestamp (each file its own grid) before the curve, and tau0 = S: a rate
stream's samples are averaged per bin (a NaN sample does not count; an empty
bin is a gap that splits the series, never filled), a run log's yaw is
interpolated linearly at the grid times inside steps of at most S (a longer
step is a gap). The refusal of irregular steps then does not apply. The
output says S, the bins, the empty bins, the mean samples per bin and the
white-noise factor sqrt(mean(1/k) mean(k)) of the counts k (in --json under
"resample"); the sampling block still shows the raw steps. Choose S above
the longest regular step (the remedy suggests 1.5 times the 99th
percentile); the curve's first taus then show the logger's sampling (a bin
mean of k samples is a boxcar average), not only the sensor, and the angle
random walk reads the white-noise factor higher than an even logger at the
same rate would: read the terms from a few S up (docs/allan.md, "Resampling
irregular timestamps"). S must be a positive, finite number of seconds.

The sensor's low-pass filter (its DLPF) makes the Allan deviation flat
below a few times its time constant, which no IEEE 952 term describes. When
the files state the filter ('# dlpf_bandwidth_hz: B' or '# dlpf_cfg: N', as
'gyro-capture stream' writes), or --bandwidth-hz B gives it, the fit gives
the white noise the shape of a first-order filter of that bandwidth below
9.47/B s (where the filtered curve is more than 2 % below N/sqrt(tau);
docs/allan.md), or on --resample bins leaves those taus out, and says so.
Without it, a fit whose curve's
short-tau end falls less steeply than the fitted terms say, or whose reduced
chi^2 is above 20, gets one warning line with the remedy, and its terms are
marked unreliable in the text and the JSON ("fit": "reliable": false,
"unreliable_reason"). The fit report states the taus it used, its reduced
chi^2 and each term's standard error.

Output: a table (tau, the Allan deviation, its confidence interval from the
equivalent degrees of freedom, EDF and the noise type the EDF assumed: the
fitted term that dominates that tau, unless --edf-noise gives one) and
the IEEE 952 terms fitted to the curve, in deg/s units and in the units
users quote (deg/sqrt(h), deg/h, deg/h/sqrt(h), and Kalibr's rad units).
Bias instability (the flat floor of the curve, deg/h) is not a random walk:
the two random walks are the angle random walk (white rate noise, the -1/2
slope) and the rate random walk (the +1/2 slope). A term the data cannot
see is printed as "not resolved" (its value 0): one the fit puts at 0, and
one that leads the model at no tau whose point has 20 degrees of freedom
(the fit is then redone without it).

--json FILE|- writes the curve (tau_s, adev_dps, ci_low_dps, ci_high_dps,
edf) and the terms under "noise_terms" (e.g. angle_random_walk_deg_per_sqrt_h,
bias_instability_deg_per_h, rate_random_walk_deg_per_h_per_sqrt_h);
'gyro-report recommend --allan-json FILE' reads it. --plot FILE draws the
curve, its intervals and the fitted lines on log-log axes (PNG, SVG or PDF
by the extension); with accelerometer columns too, FILE is the gyro
figure and FILE-accel.EXT (allan-accel.svg for allan.svg) the accelerometer
figure, a curve per axis each.

--kalibr FILE.yaml (an IMU stream with gyro and accelerometer columns)
writes Kalibr's imu.yaml: accelerometer_noise_density (m/s^2/sqrt(Hz)),
accelerometer_random_walk (m/s^3/sqrt(Hz)), gyroscope_noise_density
(rad/s/sqrt(Hz)), gyroscope_random_walk (rad/s^2/sqrt(Hz)), update_rate (Hz,
1 / tau0) and rostopic (--kalibr-rostopic, default /imu0). Each value is the
worst axis's (the largest), or with --kalibr-axes mean the mean over the
axes; the file's comments say which. A term the fit does not resolve (a
random walk the record is too short to show) is written as the upper bound
its curve allows, marked as one in the comment, never as 0. Nothing is
inflated: Kalibr users commonly multiply the noise densities by about 5 to
10 and the random walks by about 10 for a real calibration run's vibration
and unmodelled effects; the file says so and leaves that to you.

Examples:
  gyro-report allan still.csv
  gyro-report allan imu.csv --time-column stamp --time-unit ns --rate-column gx,gy,gz --rate-unit lsb:131
  gyro-report allan still.csv --json allan.json --plot allan.svg
  gyro-report allan rate.csv --taus octave --json -
  gyro-report allan pc_logger.csv --resample 0.2
  gyro-report allan imu.csv --plot allan.svg --kalibr imu.yaml --kalibr-rostopic /imu0

Exit status: 0 success, 1 bad input (message on stderr), 2 usage error.)";

/// The series read from the files (gyro/still_series.h) and, with
/// --resample, what the bins were.
struct Pooled : StillSeries {
  std::optional<ResampleStats> resample;
};

std::string files_text(const std::vector<std::string>& files) {
  std::string s;
  for (const auto& f : files) s += (s.empty() ? "" : ", ") + f;
  return s;
}

std::string_view noise_name(PowerLawNoise n) {
  switch (n) {
    case PowerLawNoise::white_phase:
      return "white_phase";
    case PowerLawNoise::flicker_phase:
      return "flicker_phase";
    case PowerLawNoise::white_rate:
      return "white_rate";
    case PowerLawNoise::flicker_rate:
      return "flicker_rate";
    case PowerLawNoise::random_walk_rate:
      return "random_walk_rate";
  }
  return "unknown";
}

/// What the split notes say, with our file boundaries told apart.
struct SplitSummary {
  std::size_t segments = 0, file_boundaries = 0, time_gaps = 0, non_finite = 0, short_segments = 0;
  std::vector<std::string> notes;
};

SplitSummary summarise_split(const AllanCurve& c, const Pooled& p) {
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

/// The time-step block printed before any curve (gyro/sampling.h), lines
/// ending in '\n'.
std::string sampling_block(const std::vector<std::string>& files, std::string_view time_column,
                           const SamplingStats& s) {
  std::string o = fmt::format("gyro-report allan: sampling of {} in {}:\n", escape_control(time_column),
                              escape_control(files_text(files)));
  o += fmt::format(
      "  steps: median {:.6g} s, 1st percentile {:.6g} s, 99th percentile {:.6g} s; {} not increasing\n",
      s.median_step_s, s.p01_step_s, s.p99_step_s, s.non_increasing);
  o +=
      fmt::format("  outside the gap window [{:.6g}, {:.6g}] s (--gap-factor {:.6g}): {:.1f} % of {} steps\n",
                  s.window_low_s, s.window_high_s, s.gap_factor, 100.0 * s.outside_share, s.steps);
  o += fmt::format("  segments: {}, the longest {:.6g} s ({} samples)\n", s.segments, s.longest_segment_s,
                   s.longest_segment_samples);
  return o;
}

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

std::string format_text(const std::vector<std::string>& files, const Pooled& p, const ColumnResult& r,
                        double confidence) {
  const AllanCurve& c = r.curve;
  const SplitSummary& split = r.split;
  const NoiseFit& fit = r.fit;
  std::string out;
  const std::string_view used = p.resample ? "bins" : "samples";
  if (p.layout) {
    out += fmt::format("Allan deviation (overlapping) of {}, column {}\n", files_text(files), r.name);
    out += fmt::format(
        "input: {} {} ({}; time column {} in {}), tau0 = {:.6g} s, {} {} used, {} "
        "segment(s)\n",
        p.imu ? "IMU stream, column" : "rate column", r.name,
        r.accel ? "g" : rate_unit_name(p.layout->rate_unit), p.layout->time_column,
        time_unit_name(p.layout->time_unit), c.tau0_s, c.samples_used, used, c.segments);
  } else {
    out += fmt::format("Allan deviation (overlapping) of {}\n", files_text(files));
    out += fmt::format("input: {}, tau0 = {:.6g} s, {} {} used, {} segment(s)\n",
                       p.kind == StillInput::angle ? "yaw angle (run log)" : "rate stream", c.tau0_s,
                       c.samples_used, used, c.segments);
  }
  if (p.resample) out += resample_line(*p.resample) + "\n";
  for (const auto& n : split.notes) out += "note: " + n + "\n";
  out += fmt::format("\n{:>12} {:>10} {:>13} {:>13} {:>13} {:>10}  {}\n", "tau_s", "m",
                     r.accel ? "adev_g" : "adev_dps", fmt::format("ci_low({:.0f}%)", confidence * 100),
                     fmt::format("ci_high({:.0f}%)", confidence * 100), "edf", "noise (for the EDF)");
  for (const AllanPoint& pt : c.points) {
    out += fmt::format("{:>12.6g} {:>10} {:>13.6g} {:>13.6g} {:>13.6g} {:>10.4g}  {}\n", pt.tau_s, pt.m,
                       pt.adev_dps, pt.ci_low_dps, pt.ci_high_dps, pt.edf, noise_name(pt.noise));
  }
  // What the fit used and how well it holds, before the terms (their
  // block stays one line per term).
  out += "\n" + fit_window_text(r.report) + "\n" +
         standard_errors_text(fit, r.accel ? accel_term_unit : noise_term_unit) + "\n";
  if (r.noise_from_fit)
    out +=
        "fit: the noise column is the fitted term that dominates each tau (outside the fitted taus, the "
        "nearest one's)\n";
  if (!r.report.check.reliable) out += "UNRELIABLE: " + r.report.check.reason + "\n";
  out += fmt::format("IEEE 952 noise terms fitted to the curve ({} points, reduced chi^2 {:.3g}):\n",
                     fit.points_used, fit.reduced_chi2);
  return out +
         axis_terms_text(fit, r.report.check.reliable, r.accel ? accel_term_table() : gyro_term_table());
}

/// The accel (or, `accel` false, the gyro) columns as allan_imu.h takes them.
std::vector<AxisFit> accel_axes(const std::vector<ColumnResult>& results, bool accel = true) {
  std::vector<AxisFit> out;
  for (const ColumnResult& r : results)
    if (r.accel == accel) out.push_back({r.name, &r.curve, &r.fit, r.report.check.reliable});
  return out;
}

std::size_t gyro_count(const std::vector<ColumnResult>& results) {
  return static_cast<std::size_t>(
      std::count_if(results.begin(), results.end(), [](const ColumnResult& r) { return !r.accel; }));
}

/// The die temperature over the record, one line.
std::string format_temperature_text(const TemperatureSummary& t) {
  if (t.samples == 0) {
    return fmt::format("\ndie temperature ({}) over the record: no sample ({} lost)\n", t.column, t.lost);
  }
  return fmt::format(
      "\ndie temperature ({}) over the record: first {:.4f} C, last {:.4f} C, min {:.4f} C, max {:.4f} C, "
      "mean {:.4f} C ({} samples, {} lost skipped)\n",
      t.column, t.first_c, t.last_c, t.min_c, t.max_c, t.mean_c(), t.samples, t.lost);
}

nlohmann::ordered_json temperature_json(const TemperatureSummary& t) {
  using nlohmann::ordered_json;
  auto value = [&](double v) { return t.samples > 0 ? ordered_json(v) : ordered_json(nullptr); };
  return {{"column", t.column},
          {"first_c", value(t.first_c)},
          {"last_c", value(t.last_c)},
          {"min_c", value(t.min_c)},
          {"max_c", value(t.max_c)},
          {"mean_c", t.samples > 0 ? ordered_json(t.mean_c()) : ordered_json(nullptr)},
          {"samples", t.samples},
          {"lost", t.lost}};
}

/// The JSON members of one curve that come before "sampling": samples_used,
/// split, notes.
void add_column_head(const ColumnResult& r, nlohmann::ordered_json& o) {
  const SplitSummary& split = r.split;
  o["samples_used"] = r.curve.samples_used;
  o["split"] = {{"split", !split.notes.empty()},
                {"segments", split.segments},
                {"time_gaps", split.time_gaps},
                {"non_finite", split.non_finite},
                {"file_boundaries", split.file_boundaries},
                {"short_segments", split.short_segments}};
  o["notes"] = split.notes;
}

/// The JSON members of one curve after "confidence": curve, noise_terms,
/// noise_terms_labelled, fit.
void add_column_tail(const ColumnResult& r, nlohmann::ordered_json& o) {
  using nlohmann::ordered_json;
  const AllanCurve& c = r.curve;
  const NoiseFit& fit = r.fit;
  ordered_json curve;
  auto array = [&](const std::string& name, auto get) {
    ordered_json a = ordered_json::array();
    for (const AllanPoint& q : c.points) a.push_back(get(q));
    curve[name] = std::move(a);
  };
  const std::string unit = r.accel ? "g" : "dps";  // an accel column's curve is in g
  array("tau_s", [](const AllanPoint& q) { return q.tau_s; });
  array("m", [](const AllanPoint& q) { return q.m; });
  array("adev_" + unit, [](const AllanPoint& q) { return q.adev_dps; });
  array("ci_low_" + unit, [](const AllanPoint& q) { return q.ci_low_dps; });
  array("ci_high_" + unit, [](const AllanPoint& q) { return q.ci_high_dps; });
  array("edf", [](const AllanPoint& q) { return q.edf; });
  array("terms", [](const AllanPoint& q) { return q.terms; });
  array("noise", [](const AllanPoint& q) { return std::string(noise_name(q.noise)); });
  o["curve"] = std::move(curve);
  add_terms_json(fit, r.accel ? accel_term_table() : gyro_term_table(), o);
  ordered_json resolved = ordered_json::object();
  ordered_json not_leading = ordered_json::object();
  ordered_json standard_error = ordered_json::object();
  ordered_json units = ordered_json::object();
  for (std::size_t i = 0; i < kNoiseTermCount; ++i) {
    const auto term = static_cast<NoiseTerm>(i);
    const std::string key(noise_term_key(term));
    resolved[key] = static_cast<bool>(fit.resolved[i]);
    not_leading[key] = static_cast<bool>(fit.not_leading[i]);
    standard_error[key] = fit.standard_error[i];
    units[key] = r.accel ? accel_term_unit(term) : noise_term_unit(term);
  }
  o["fit"] = {{"resolved", std::move(resolved)},
              {"not_leading", std::move(not_leading)},
              {"standard_error", std::move(standard_error)},
              {"standard_error_units", std::move(units)},
              {"reduced_chi2", fit.reduced_chi2},
              {"points_used", fit.points_used},
              {"gauss_markov", gauss_markov_fit_json(fit)}};
  o["fit"].update(fit_report_json(r.report));
}

/// One curve: the layout allan has always written. Several rate columns:
/// what they share at the top (files, input, tau0_s, sampling, resample,
/// taus, confidence), "rate_columns" (their order) and "columns", one object
/// per column named by it holding that column's members of the one-curve
/// layout (samples_used, split, notes, curve, noise_terms,
/// noise_terms_labelled, fit).
std::string format_json(const std::vector<std::string>& files, const Pooled& p,
                        const std::vector<ColumnResult>& results, const AllanOptions& opt,
                        std::string_view taus) {
  using nlohmann::ordered_json;
  ordered_json o;
  o["files"] = files;
  o["input"] = p.kind == StillInput::angle ? "angle" : "rate";
  o["tau0_s"] = results.front().curve.tau0_s;
  const bool one = results.size() == 1;
  if (one) add_column_head(results.front(), o);
  o["sampling"] = sampling_json(p.sampling);
  o["resample"] = p.resample ? resample_json(*p.resample) : ordered_json(nullptr);
  o["taus"] = std::string(taus);
  o["confidence"] = opt.confidence;
  // An IMU stream: the die temperature (null without a temp_c column).
  auto add_temperature = [&] {
    if (p.imu) o["temperature"] = p.temperature ? temperature_json(*p.temperature) : ordered_json(nullptr);
  };
  if (one) {
    add_column_tail(results.front(), o);
    add_temperature();
    return json_text(o);
  }
  ordered_json names = ordered_json::array();
  ordered_json columns = ordered_json::object();
  for (const ColumnResult& r : results) {
    names.push_back(r.name);
    ordered_json c;
    add_column_head(r, c);
    add_column_tail(r, c);
    columns[r.name] = std::move(c);
  }
  o["rate_columns"] = std::move(names);
  o["columns"] = std::move(columns);
  if (p.imu && gyro_count(results) > 0) {
    const std::vector<AxisFit> gyro = accel_axes(results, false);
    o["mean_over_axes"] = mean_terms_json(gyro, gyro_term_table());
    o["mean_over_axes_unreliable_on"] = unreliable_axes_json(gyro);
  }
  if (const auto accel = accel_axes(results); !accel.empty()) {  // allan_imu.h
    ordered_json list = ordered_json::array();
    for (const AxisFit& a : accel) list.push_back(a.name);
    o["accel_columns"] = std::move(list);
    o["accel_mean_over_axes"] = mean_terms_json(accel, accel_term_table());
    o["accel_mean_over_axes_unreliable_on"] = unreliable_axes_json(accel);
  }
  add_temperature();
  return json_text(o);
}

/// The data points (with their confidence intervals as bars) and the fitted
/// model of one curve (its white term shaped by `white` when the fit was).
std::pair<Series, Series> curve_series(const AllanCurve& c, const NoiseFit& fit,
                                       const WhiteNoiseFilter& white) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Series data, model;
  data.markers = true;
  data.line = false;
  for (const AllanPoint& p : c.points) {
    if (!(p.adev_dps > 0.0) || !(p.tau_s > 0.0)) continue;
    data.x.push_back(p.tau_s);
    data.y.push_back(p.adev_dps);
    const bool ci = p.ci_low_dps > 0.0 && p.ci_high_dps > 0.0;
    data.y_low.push_back(ci ? p.ci_low_dps : kNaN);
    data.y_high.push_back(ci ? p.ci_high_dps : kNaN);
    const double m = noise_model_adev(fit.terms, p.tau_s, white);
    if (m > 0.0) {
      model.x.push_back(p.tau_s);
      model.y.push_back(m);
    }
  }
  return {std::move(data), std::move(model)};
}

/// The log-log figure: the curve with its confidence intervals as bars, the
/// fitted model and each resolved term alone, on log axes (decades 10^k).
/// Several rate columns: each column's curve and fitted model in a colour
/// of its own, named by the column (the terms alone would crowd it).
Plot allan_plot(const std::vector<ColumnResult>& results, double confidence) {
  Plot plot;
  plot.title = "Allan deviation (overlapping) and the fitted IEEE 952 terms";
  plot.x_label = "Averaging time tau (s)";
  plot.y_label = "Allan deviation sigma(tau) (deg/s)";
  plot.log_x = true;
  plot.log_y = true;
  if (results.size() > 1) {
    for (std::size_t k = 0; k < results.size(); ++k) {
      auto [data, model] = curve_series(results[k].curve, results[k].fit, results[k].report.white_filter);
      data.label = fmt::format("{} ADEV ({:.0f}% CI)", results[k].name, confidence * 100);
      model.label = fmt::format("{} fit", results[k].name);
      data.colour = model.colour = static_cast<int>(k);
      plot.series.push_back(std::move(data));
      if (!model.x.empty()) plot.series.push_back(std::move(model));
    }
    return plot;
  }
  const AllanCurve& c = results.front().curve;
  const NoiseFit& fit = results.front().fit;
  auto [data, model] = curve_series(c, fit, results.front().report.white_filter);
  data.label = fmt::format("ADEV ({:.0f}% CI)", confidence * 100);
  model.label = "fit";
  plot.series.push_back(std::move(data));
  if (!model.x.empty()) plot.series.push_back(std::move(model));
  // Short legend names (the legend box is narrow); the caption and docs spell them out.
  constexpr std::array<std::string_view, kNoiseTermCount> kNames{"Q",     "ARW N",  "BI B",
                                                                 "RRW K", "ramp R", "GM bias"};
  // Term lines are clipped to a decade below the data so the axis stays on the data.
  double lowest = std::numeric_limits<double>::infinity();
  for (const AllanPoint& p : c.points) {
    if (p.adev_dps > 0.0) lowest = std::min(lowest, p.adev_dps);
  }
  for (std::size_t k = 0; k < kNoiseTermCount; ++k) {
    if (!fit.resolved[k]) continue;
    Series s;
    s.label = std::string(kNames[k]);
    for (const AllanPoint& p : c.points) {
      const double v = noise_term_adev(fit.terms, static_cast<NoiseTerm>(k), p.tau_s);
      if (v > 0.1 * lowest && p.tau_s > 0.0) {
        s.x.push_back(p.tau_s);
        s.y.push_back(v);
      }
    }
    if (!s.x.empty()) plot.series.push_back(std::move(s));
  }
  return plot;
}

Result<PlotFormat> plot_format_of(const std::string& path) {
  const auto dot = path.rfind('.');
  std::string ext = dot == std::string::npos ? std::string() : path.substr(dot + 1);
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == "png") return PlotFormat::png;
  if (ext == "svg") return PlotFormat::svg;
  if (ext == "pdf") return PlotFormat::pdf;
  return make_error(Errc::invalid_argument,
                    fmt::format("--plot {}: the file name must end in .png, .svg or .pdf", path));
}

/// The options of `gyro-report allan`, as parsed.
struct AllanArgs {
  std::vector<std::string> files;
  std::string taus = "decade20", json_path, plot_path;
  double gap_factor = 1.5, confidence = AllanOptions{}.confidence;
  bool quiet = false;
  std::string fit_terms = "q,arw,bi,rrw,ramp,gm";
  double fit_tau_min_s = 0.0, fit_tau_max_s = std::numeric_limits<double>::infinity();
  std::string edf_noise = "auto";
  /// Another logger's recording: given, any of these reads every file as one
  /// (gyro/recording_reader.h); empty: not given.
  std::string time_column, time_unit, rate_column, rate_unit;
  std::optional<std::string> resample;  ///< --resample S, as given
};

/// The layout the --time-column, --time-unit, --rate-column and --rate-unit
/// options ask for (nullopt when none is given: our own formats), or what
/// is wrong with them.
Result<std::optional<RecordingLayout>> recording_layout(const AllanArgs& a) {
  if (a.time_column.empty() && a.time_unit.empty() && a.rate_column.empty() && a.rate_unit.empty()) {
    return std::optional<RecordingLayout>{};
  }
  RecordingLayout layout;
  if (!a.time_column.empty()) layout.time_column = a.time_column;
  if (!a.time_unit.empty()) {
    auto u = parse_time_unit(a.time_unit);
    if (!u) return make_error(Errc::invalid_argument, "--time-unit: " + u.error().message);
    layout.time_unit = *u;
  }
  if (!a.rate_column.empty()) {
    layout.rate_columns.clear();
    for (const std::string_view name : apps::split_comma_list(a.rate_column)) {
      if (name.empty()) {
        return make_error(
            Errc::invalid_argument,
            fmt::format("--rate-column: empty column name in '{}' (NAME[,NAME...])", a.rate_column));
      }
      if (std::find(layout.rate_columns.begin(), layout.rate_columns.end(), name) !=
          layout.rate_columns.end()) {
        return make_error(Errc::invalid_argument, fmt::format("--rate-column: '{}' given twice", name));
      }
      layout.rate_columns.emplace_back(name);
    }
  }
  if (std::find(layout.rate_columns.begin(), layout.rate_columns.end(), layout.time_column) !=
      layout.rate_columns.end()) {
    return make_error(Errc::invalid_argument,
                      fmt::format("--rate-column: '{}' is the time column", layout.time_column));
  }
  if (!a.rate_unit.empty()) {
    auto u = parse_rate_unit(a.rate_unit);
    if (!u) return make_error(Errc::invalid_argument, "--rate-unit: " + u.error().message);
    layout.rate_unit = *u;
  }
  return std::optional<RecordingLayout>{std::move(layout)};
}

int run_allan(const AllanArgs& args, const AllanImuArgs& imu, const FilterArgs& filter_args) {
  const auto& [files, taus, json_path, plot_path, gap_factor, confidence, quiet, fit_terms, fit_tau_min_s,
               fit_tau_max_s, edf_noise, time_column, time_unit, rate_column, rate_unit, resample] = args;
  auto usage = [](const std::string& m) { return apps::usage_error("gyro-report allan", m); };
  auto fail = [](const std::string& m) {
    fmt::print(stderr, "gyro-report allan: error: {}\n", escape_control(m));
    return exit_code::failed;
  };

  AllanOptions opt;
  opt.confidence = confidence;
  opt.gap_factor = gap_factor;
  if (taus == "octave") {
    opt.spacing = TauSpacing::octave;
  } else if (taus == "all") {
    opt.spacing = TauSpacing::all;
  } else if (taus.starts_with("decade")) {
    const auto k = parse_log_number(std::string_view(taus).substr(6));
    if (!k || *k != std::floor(*k) || *k < 1 || *k > 1000) return usage("--taus: decadeK needs K in 1..1000");
    opt.spacing = TauSpacing::per_decade;
    opt.per_decade = static_cast<int>(*k);
  } else {
    return usage(fmt::format("--taus: '{}' is not decade20, decadeK, octave or all", taus));
  }
  NoiseFitOptions fit_opt;
  fit_opt.fit = {};
  fit_opt.tau_min_s = fit_tau_min_s;
  fit_opt.tau_max_s = fit_tau_max_s;
  for (const std::string_view item : apps::split_comma_list(fit_terms)) {
    constexpr std::array<std::string_view, kNoiseTermCount> kShort{"q", "arw", "bi", "rrw", "ramp", "gm"};
    const auto it = std::find(kShort.begin(), kShort.end(), item);
    if (it == kShort.end())
      return usage(fmt::format("--fit: '{}' is not one of q, arw, bi, rrw, ramp, gm", item));
    fit_opt.fit[static_cast<std::size_t>(it - kShort.begin())] = true;
  }
  if (!(fit_tau_max_s > fit_tau_min_s)) return usage("--fit-tau-max must be above --fit-tau-min");
  if (edf_noise != "auto") {
    constexpr std::array<PowerLawNoise, 4> kTypes{PowerLawNoise::white_phase, PowerLawNoise::white_rate,
                                                  PowerLawNoise::flicker_rate,
                                                  PowerLawNoise::random_walk_rate};
    const auto it = std::find_if(kTypes.begin(), kTypes.end(),
                                 [&](PowerLawNoise n) { return noise_name(n) == edf_noise; });
    if (it == kTypes.end()) {
      return usage(fmt::format(
          "--edf-noise: '{}' is not auto, white_phase, white_rate, flicker_rate or random_walk_rate",
          edf_noise));
    }
    opt.auto_noise = false;
    opt.noise = *it;
  }
  std::optional<double> resample_s;
  if (resample) {
    resample_s = parse_log_number(*resample);
    if (!resample_s || !(*resample_s > 0.0)) {
      return usage(fmt::format(
          "--resample: the bin length S must be a positive, finite number of seconds (e.g. 0.2), got '{}'",
          escape_control(*resample)));
    }
  }
  std::optional<PlotFormat> plot_format;
  if (!plot_path.empty()) {
    auto f = plot_format_of(plot_path);
    if (!f) return usage(f.error().message);
    plot_format = *f;
  }

  auto layout = recording_layout(args);
  if (!layout) return usage(layout.error().message);
  StillSeriesOptions read_opt;
  read_opt.gap_factor = gap_factor;
  read_opt.layout = *layout;
  read_opt.keep_rate_times = resample_s.has_value();
  read_opt.imu_accel = true;  // an IMU stream's accelerometer columns too (allan_imu.h)
  auto series = read_still_series(files, read_opt);
  if (!series) return fail(series.error().message);
  Pooled pooled{std::move(*series), std::nullopt};
  for (const auto& w : pooled.warnings) {
    if (!quiet) fmt::print(stderr, "gyro-report allan: warning: {}\n", escape_control(w));
  }
  // The time steps, before any curve: a failure below always shows them.
  const SamplingStats& sampling = pooled.sampling;
  const std::string block =
      sampling_block(files, pooled.layout ? pooled.layout->time_column : std::string("t_s"), sampling);
  if (!quiet) fmt::print(stderr, "{}", block);
  auto fail_short = [&](const std::string& m) {
    if (quiet) fmt::print(stderr, "{}", block);
    fail(m);
    fmt::print(
        stderr, "{}",
        pooled.resample ? short_resampled_help(*pooled.resample, sampling) : short_data_help(sampling));
    return exit_code::failed;
  };
  // --resample: the series becomes the bins (tau0 = S), a regular grid.
  // Every column on the same timestamps, so the same grid; the statistics
  // shown are the first column's (they differ only where a column has NaN).
  std::vector<ResampledSeries> bins;
  if (resample_s) {
    for (const std::vector<double>& column : pooled.values) {
      auto r = pooled.kind == StillInput::angle ? resample_angle(pooled.t_s, column, *resample_s)
                                                : resample_rate(pooled.t_s, column, *resample_s);
      if (!r) return fail(fmt::format("{}: {}", files_text(files), r.error().message));
      r->stats.dropped -= std::min(r->stats.dropped, pooled.file_boundaries);  // our separators
      bins.push_back(std::move(*r));
    }
    pooled.resample = bins.front().stats;
    if (!quiet) {
      fmt::print(stderr, "gyro-report allan: {}\n", resample_line(bins.front().stats));
      if (*resample_s <= sampling.p99_step_s) {
        fmt::print(
            stderr,
            "gyro-report allan: warning: bins of {:.6g} s are not longer than the 99th percentile step "
            "({:.6g} s): regular steps leave bins empty or nearly, and the curve shows the logger's "
            "pattern more than the sensor (try --resample {:.3g})\n",
            *resample_s, sampling.p99_step_s, suggested_bin_s(sampling));
      }
    }
  }
  // Steps inside the window count as tau0 exactly: refuse when the ones it
  // accepts stray too far from tau0 (a wide --gap-factor over bursts).
  // Resampled bins are on a regular grid whatever the steps were.
  if (bins.empty() && std::isfinite(sampling.accepted_p99_step_s) && !steps_keep_tau(sampling)) {
    if (quiet) fmt::print(stderr, "{}", block);
    fail(fmt::format(
        "{}: irregular time steps: the steps the gap window accepts (1st..99th percentile {:.6g} .. "
        "{:.6g} s) differ from tau0 = {:.6g} s by more than a factor {}, so tau = m * tau0 would be "
        "wrong; no curve is computed, whatever --gap-factor says",
        files_text(files), sampling.accepted_p01_step_s, sampling.accepted_p99_step_s, sampling.median_step_s,
        kTauStepBound));
    fmt::print(stderr, "gyro-report allan: reason: {}\ngyro-report allan: remedy: {}\n",
               split_reason(pooled.sampling_at_bound), irregular_remedy(sampling));
    return exit_code::failed;
  }
  // The sensor's filter: the fit gives the white term its shape, or starts
  // where it stops bending the curve.
  auto filter_read = fit_filter(files, filter_args);
  if (!filter_read) return fail(filter_read.error().message);
  const FitFilter& filter = *filter_read;
  const BelowBend below_bend =
      bins.empty() && pooled.kind != StillInput::angle ? BelowBend::shaped : BelowBend::left_out;
  if (!quiet) {
    for (const std::string& n : filter.notes)
      fmt::print(stderr, "gyro-report allan: note: {}\n", escape_control(n));
  }
  // One curve and one set of terms per rate column (the yaw angle: one).
  std::vector<ColumnResult> results;
  for (std::size_t k = 0; k < pooled.values.size(); ++k) {
    ColumnResult r;
    if (pooled.layout) r.name = pooled.layout->rate_columns[k];
    r.accel = pooled.imu && is_accel_column(r.name);
    // Which column failed, when there are several.
    const std::string what = pooled.values.size() > 1
                                 ? fmt::format("{} (column {})", files_text(files), r.name)
                                 : files_text(files);
    Result<AllanCurve> curve =
        !bins.empty()
            ? (pooled.kind == StillInput::angle ? allan_from_angle(bins[k].value, *resample_s, opt)
                                                : allan_from_rate_in_place(bins[k].value, *resample_s, opt))
        : pooled.kind == StillInput::angle
            ? allan_from_timed_angle(pooled.t_s, pooled.values[k], opt)
            : allan_from_rate_in_place(pooled.values[k], pooled.rate_tau0_s, opt);
    if (!curve) return fail_short(fmt::format("{}: not enough data: {}", what, curve.error().message));
    if (curve->points.empty()) {
      return fail_short(
          fmt::format("{}: not enough data: no tau fits in the longest segment ({} samples used)", what,
                      curve->samples_used));
    }
    const NoiseFitOptions col_opt = fit_options_for_filter(filter, curve->tau0_s, below_bend, fit_opt);
    auto fit = fit_noise_terms(curve->points, col_opt);
    if (!fit && filter.bandwidth_hz && below_bend == BelowBend::left_out) {
      return fail_short(fmt::format(
          "{}: not enough data to fit the noise terms above tau = {:.3g} s, where the {:g} Hz low-pass ({}) "
          "stops bending the curve ({} taus in all): {}",
          what, filter.bend_tau_s, *filter.bandwidth_hz, filter.from, curve->points.size(),
          fit.error().message));
    }
    if (!fit) {
      return fail_short(fmt::format("{}: not enough data to fit the noise terms ({} taus): {}", what,
                                    curve->points.size(), fit.error().message));
    }
    // The noise column (each EDF's assumption) from the fitted model, unless
    // --edf-noise fixed it; the terms stay those of this fit (docs/allan.md).
    if (opt.auto_noise) {
      if (auto typed = set_noise_from_fit(*curve, fit->terms, col_opt); !typed)
        return fail_short(fmt::format("{}: the noise types from the fit: {}", what, typed.error().message));
      r.noise_from_fit = true;
    }
    r.split = summarise_split(*curve, pooled);
    r.curve = std::move(*curve);
    r.fit = std::move(*fit);
    r.report = fit_report(r.curve, r.fit, col_opt, filter);
    results.push_back(std::move(r));
  }
  // Accepted steps that keep tau right can still cut the record into pieces
  // too short for the long taus (a jittery logger whose steps cross the
  // window's edge): the curve is then right but short, and its last points
  // are few; say so, with the remedy, rather than let it pass as the record
  // (after the curve: when it cannot be computed, the failure says it all).
  if (bins.empty() && fragmented(sampling) && !quiet) {
    fmt::print(stderr,
               "gyro-report allan: warning: irregular time steps cut the series short: {}; the curve "
               "stops at the longest segment and its long-tau end (a bias instability read there) is "
               "not the whole record's\ngyro-report allan: remedy: {}\n",
               split_reason(sampling), irregular_remedy(sampling));
  }
  for (const ColumnResult& r : results) {
    if (!r.report.check.reliable) {
      fmt::print(stderr, "gyro-report allan: warning: {}{}\n",
                 r.name.empty() ? "" : "column " + r.name + ": ",
                 escape_control(unreliable_warning(r.report)));
    }
  }
  if (!quiet) {
    // The splits come from the time steps, the same for every column, except
    // NaN values: each column's notes once, named when there are several.
    for (const ColumnResult& r : results) {
      for (const auto& n : r.split.notes) {
        fmt::print(stderr, "gyro-report allan: note: {}{}\n", r.name.empty() ? "" : "column " + r.name + ": ",
                   escape_control(n));
      }
    }
  }

  std::string stdout_text;
  for (std::size_t k = 0; k < results.size(); ++k) {
    stdout_text += (k ? "\n" : "") + format_text(files, pooled, results[k], opt.confidence);
  }
  if (pooled.imu && gyro_count(results) > 1)
    stdout_text += mean_terms_text(accel_axes(results, false), "noise terms", gyro_term_table());
  const std::vector<AxisFit> accel = accel_axes(results);
  if (accel.size() > 1)
    stdout_text += mean_terms_text(accel, "accelerometer noise terms", accel_term_table());
  if (pooled.temperature) stdout_text += format_temperature_text(*pooled.temperature);
  // Kalibr's imu.yaml, before any file is written (a refusal writes none).
  std::string kalibr;
  if (!imu.kalibr_path.empty()) {
    auto y = kalibr_yaml(accel_axes(results, false), accel, results.front().curve.tau0_s, imu.rostopic,
                         imu.axes == "mean" ? KalibrAxes::mean : KalibrAxes::worst, files_text(files));
    if (!y) {
      return fail(
          fmt::format("--kalibr {}: {}; record every channel with 'gyro-capture stream --channels "
                      "gx,gy,gz,ax,ay,az,temp'",
                      imu.kalibr_path, y.error().message));
    }
    kalibr = std::move(*y);
  }
  if (!json_path.empty()) {
    std::string json = format_json(files, pooled, results, opt, taus);
    if (json_path == "-") {
      stdout_text = std::move(json);
    } else if (auto w = write_output(json_path, json); !w) {
      return fail(w.error().message);
    }
  }
  if (plot_format) {
    // A gyro figure and an accelerometer figure, each a curve per axis.
    std::vector<ColumnResult> gyro_columns, accel_columns;
    for (const ColumnResult& r : results) (r.accel ? accel_columns : gyro_columns).push_back(r);
    std::vector<std::pair<std::string, Plot>> figures;
    if (!gyro_columns.empty()) figures.emplace_back(plot_path, allan_plot(gyro_columns, opt.confidence));
    if (!accel_columns.empty()) {
      Plot p = allan_plot(accel_columns, opt.confidence);
      make_accel_figure(p);
      figures.emplace_back(gyro_columns.empty() ? plot_path : accel_plot_path(plot_path), std::move(p));
    }
    for (const auto& [path, plot] : figures) {
      auto bytes = render(plot, *plot_format);
      if (!bytes) return fail(bytes.error().message);
      if (auto w = write_output(path, *bytes); !w) return fail(w.error().message);
      if (!quiet) fmt::print(stderr, "gyro-report allan: wrote the figure {}\n", escape_control(path));
    }
  }
  if (!imu.kalibr_path.empty()) {
    if (auto w = write_output(imu.kalibr_path, kalibr); !w) return fail(w.error().message);
    if (!quiet) fmt::print(stderr, "gyro-report allan: wrote Kalibr's {}\n", escape_control(imu.kalibr_path));
  }
  if (auto w = write_output("-", stdout_text); !w) return fail(w.error().message);
  return exit_code::ok;
}

}  // namespace

apps::Subcommand add_allan_command(CLI::App& parent) {
  CLI::App& app = subcommand(parent, "allan", kAllanHelp, 30);
  auto a = std::make_shared<AllanArgs>();
  auto filter = std::make_shared<FilterArgs>();
  auto& [files, taus, json_path, plot_path, gap_factor, confidence, quiet, fit_terms, fit_tau_min_s,
         fit_tau_max_s, edf_noise, time_column, time_unit, rate_column, rate_unit, resample] = *a;
  app.add_option("FILE", files,
                 "run logs (yaw), rate streams (t_s,rate_dps) or IMU streams (every gyro axis), one kind; or "
                 "another logger's recordings (--time-column, --rate-column)")
      ->required();
  app.add_option("--taus", taus,
                 "tau spacing: decade20 (20 per decade; decadeK for K per decade), octave or all")
      ->default_val("decade20");
  app.add_option("--json", json_path, "write the curve and the fitted terms as JSON to FILE, '-' for stdout")
      ->type_name("FILE|-");
  app.add_option("--plot", plot_path, "write a log-log figure to FILE (.png, .svg or .pdf)")
      ->type_name("FILE");
  app.add_option("--gap-factor", gap_factor,
                 "a time step outside [tau0/G, tau0*G] splits the series (a result over accepted "
                 "steps beyond tau0 x [1/1.5, 1.5] is refused)")
      ->default_val(1.5)
      ->check(CLI::Range(1.000001, 1e6));
  app.add_option("--confidence", confidence, "confidence level of the intervals (default one sigma, 0.683)")
      ->check(CLI::Range(0.01, 0.9999));
  app.add_option(
         "--fit", fit_terms,
         "terms to fit, comma-separated: q (quantisation), arw (angle random walk), bi (bias instability), "
         "rrw (rate random walk), ramp (rate ramp), gm (a Gauss-Markov bias: its sd and correlation time)")
      ->default_val("q,arw,bi,rrw,ramp,gm");
  app.add_option("--fit-tau-min", fit_tau_min_s, "fit only taus >= this, s (e.g. above the DLPF's time)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--fit-tau-max", fit_tau_max_s, "fit only taus <= this, s")->check(CLI::PositiveNumber);
  app.add_option("--edf-noise", edf_noise,
                 "noise type the EDF (and so the intervals and the fit's weights) assumes at every tau: auto "
                 "(the fit weighs by the curve's local slope; the column then shows the fitted term that "
                 "dominates each tau), white_phase, white_rate, flicker_rate, random_walk_rate")
      ->default_val("auto");
  app.add_option("--time-column", time_column,
                 "another logger's recording: the time column's name in its header row (default t_s)")
      ->type_name("NAME");
  app.add_option("--time-unit", time_unit,
                 "the time column's unit: s, ms, us or ns (default s), counted from any epoch")
      ->type_name("s|ms|us|ns");
  app.add_option("--rate-column", rate_column,
                 "the rate column(s), comma-separated: one curve and one set of terms per column (default "
                 "rate_dps)")
      ->type_name("NAME[,NAME...]");
  app.add_option("--rate-unit", rate_unit,
                 "the rate columns' unit: deg/s, rad/s or lsb:SCALE, SCALE in LSB per deg/s, e.g. lsb:131 "
                 "(default deg/s)")
      ->type_name("deg/s|rad/s|lsb:SCALE");
  app.add_option_function<std::string>(
         "--resample", [a](const std::string& v) { a->resample = v; },
         "average the rate into bins of S seconds on a uniform grid from the first timestamp (a yaw log: "
         "the angle interpolated at the grid times) before the curve; tau0 = S; an empty bin splits "
         "the series; for irregular timestamps")
      ->type_name("S");
  add_filter_options(app, filter);
  app.add_flag("-q,--quiet", quiet, "no notes on stderr");
  auto imu = std::make_shared<AllanImuArgs>();
  add_allan_imu_options(app, *imu);
  return {&app, [a, imu, filter] { return run_allan(*a, *imu, *filter); }};
}

}  // namespace gyro::report
