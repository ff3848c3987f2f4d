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

#include "allan_column.h"
#include "allan_fit_window.h"
#include "allan_imu.h"
#include "allan_json.h"
#include "allan_plot.h"
#include "allan_sampling_text.h"
#include "allan_text.h"
#include "cli_subcommand.h"
#include "gyro/allan.h"
#include "gyro/allan_noise_from_fit.h"
#include "gyro/allan_option_names.h"
#include "gyro/log.h"
#include "gyro/name_list.h"
#include "gyro/noise_terms.h"
#include "gyro/recording_reader.h"
#include "gyro/resample.h"
#include "gyro/sampling.h"
#include "gyro/still_series.h"
#include "gyro/text_escape.h"
#include "gyro_apps/comma_list.h"
#include "gyro_apps/command_line.h"
#include "plot_renderer.h"
#include "report.h"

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

/// What the options ask for, checked.
struct AllanSettings {
  AllanOptions opt;
  NoiseFitOptions fit_opt;
  std::optional<double> resample_s;  ///< --resample S
  std::optional<PlotFormat> plot_format;
  StillSeriesOptions read_opt;
};

/// The settings of `a`, or the usage error's message.
Result<AllanSettings> allan_settings(const AllanArgs& a) {
  auto usage = [](std::string m) { return make_error(Errc::invalid_argument, std::move(m)); };
  AllanSettings s;
  s.opt.confidence = a.confidence;
  s.opt.gap_factor = a.gap_factor;
  if (auto spacing = set_tau_spacing(a.taus, s.opt); !spacing)
    return usage("--taus: " + spacing.error().message);
  s.fit_opt.fit = {};
  s.fit_opt.tau_min_s = a.fit_tau_min_s;
  s.fit_opt.tau_max_s = a.fit_tau_max_s;
  for (const std::string_view item : apps::split_comma_list(a.fit_terms)) {
    constexpr std::array<std::string_view, kNoiseTermCount> kShort{"q", "arw", "bi", "rrw", "ramp", "gm"};
    const auto it = std::find(kShort.begin(), kShort.end(), item);
    if (it == kShort.end())
      return usage(fmt::format("--fit: '{}' is not one of q, arw, bi, rrw, ramp, gm", item));
    s.fit_opt.fit[static_cast<std::size_t>(it - kShort.begin())] = true;
  }
  if (!(a.fit_tau_max_s > a.fit_tau_min_s)) return usage("--fit-tau-max must be above --fit-tau-min");
  if (a.edf_noise != "auto") {
    const auto type = parse_power_law_noise(a.edf_noise);
    if (!type) {
      return usage(fmt::format("--edf-noise: '{}' is not auto, {}", a.edf_noise, power_law_noise_choices()));
    }
    s.opt.auto_noise = false;
    s.opt.noise = *type;
  }
  if (a.resample) {
    s.resample_s = parse_log_number(*a.resample);
    if (!s.resample_s || !(*s.resample_s > 0.0)) {
      return usage(fmt::format(
          "--resample: the bin length S must be a positive, finite number of seconds (e.g. 0.2), got '{}'",
          escape_control(*a.resample)));
    }
  }
  if (!a.plot_path.empty()) {
    auto f = plot_format_of_path(a.plot_path);
    if (!f) return usage(f.error().message);
    s.plot_format = *f;
  }
  auto layout = recording_layout(a);
  if (!layout) return usage(layout.error().message);
  s.read_opt.gap_factor = a.gap_factor;
  s.read_opt.layout = *layout;
  s.read_opt.keep_rate_times = s.resample_s.has_value();
  s.read_opt.imu_accel = true;  // an IMU stream's accelerometer columns too (allan_imu.h)
  return s;
}

/// The series as --resample's bins (tau0 = S), one per column. Every column
/// has the same timestamps, so the same grid; pooled.resample becomes the
/// first column's statistics (they differ only where a column has NaN).
Result<std::vector<ResampledSeries>> resample_columns(const std::vector<std::string>& files,
                                                      PooledSeries& pooled, double bin_s) {
  std::vector<ResampledSeries> bins;
  for (const std::vector<double>& column : pooled.values) {
    auto r = pooled.kind == StillInput::angle ? resample_angle(pooled.t_s, column, bin_s)
                                              : resample_rate(pooled.t_s, column, bin_s);
    if (!r) return make_error(r.error().code, fmt::format("{}: {}", name_list(files), r.error().message));
    r->stats.dropped -= std::min(r->stats.dropped, pooled.file_boundaries);  // our separators
    bins.push_back(std::move(*r));
  }
  pooled.resample = bins.front().stats;
  return bins;
}

/// One curve and one set of terms per rate column (the yaw angle: one), from
/// the bins when there are any; the error says which column and why (not
/// enough data for a curve or a fit). The rate values (the bins' with
/// --resample) are used up: the curve is computed in their place.
Result<std::vector<ColumnResult>> fit_columns(const std::vector<std::string>& files, PooledSeries& pooled,
                                              std::vector<ResampledSeries>& bins,
                                              const AllanSettings& settings, const FitFilter& filter,
                                              BelowBend below_bend) {
  const AllanOptions& opt = settings.opt;
  auto short_of = [](std::string m) { return make_error(Errc::too_few_points, std::move(m)); };
  std::vector<ColumnResult> results;
  for (std::size_t k = 0; k < pooled.values.size(); ++k) {
    ColumnResult r;
    if (pooled.layout) r.name = pooled.layout->rate_columns[k];
    r.accel = pooled.imu && is_accel_column(r.name);
    // Which column failed, when there are several.
    const std::string what =
        pooled.values.size() > 1 ? fmt::format("{} (column {})", name_list(files), r.name) : name_list(files);
    // The bins are on a grid of tau0 = S; the values read are timed (an
    // angle) or at the rate series' tau0.
    const bool binned = !bins.empty();
    std::vector<double>& values = binned ? bins[k].value : pooled.values[k];
    Result<AllanCurve> curve =
        pooled.kind != StillInput::angle
            ? allan_from_rate_in_place(values, binned ? *settings.resample_s : pooled.rate_tau0_s, opt)
        : binned ? allan_from_angle(values, *settings.resample_s, opt)
                 : allan_from_timed_angle(pooled.t_s, values, opt);
    if (!curve) return short_of(fmt::format("{}: not enough data: {}", what, curve.error().message));
    if (curve->points.empty()) {
      return short_of(fmt::format("{}: not enough data: no tau fits in the longest segment ({} samples used)",
                                  what, curve->samples_used));
    }
    const NoiseFitOptions col_opt =
        fit_options_for_filter(filter, curve->tau0_s, below_bend, settings.fit_opt);
    auto fit = fit_noise_terms(curve->points, col_opt);
    if (!fit && filter.bandwidth_hz && below_bend == BelowBend::left_out) {
      return short_of(fmt::format(
          "{}: not enough data to fit the noise terms above tau = {:.3g} s, where the {:g} Hz low-pass ({}) "
          "stops bending the curve ({} taus in all): {}",
          what, filter.bend_tau_s, *filter.bandwidth_hz, filter.from, curve->points.size(),
          fit.error().message));
    }
    if (!fit) {
      return short_of(fmt::format("{}: not enough data to fit the noise terms ({} taus): {}", what,
                                  curve->points.size(), fit.error().message));
    }
    // The noise column (each EDF's assumption) from the fitted model, unless
    // --edf-noise fixed it; the terms stay those of this fit (docs/allan.md).
    if (opt.auto_noise) {
      if (auto typed = set_noise_from_fit(*curve, fit->terms, col_opt); !typed)
        return short_of(fmt::format("{}: the noise types from the fit: {}", what, typed.error().message));
      r.noise_from_fit = true;
    }
    r.split = summarise_split(*curve, pooled);
    r.curve = std::move(*curve);
    r.fit = std::move(*fit);
    r.report = fit_report(r.curve, r.fit, col_opt, filter);
    results.push_back(std::move(r));
  }
  return results;
}

int run_allan(const AllanArgs& args, const AllanImuArgs& imu, const FilterArgs& filter_args) {
  const std::vector<std::string>& files = args.files;
  const bool quiet = args.quiet;
  auto fail = [](const std::string& m) {
    fmt::print(stderr, "gyro-report allan: error: {}\n", escape_control(m));
    return exit_code::failed;
  };
  auto settings = allan_settings(args);
  if (!settings) return apps::usage_error("gyro-report allan", settings.error().message);
  const AllanOptions& opt = settings->opt;
  const std::optional<double>& resample_s = settings->resample_s;

  auto series = read_still_series(files, settings->read_opt);
  if (!series) return fail(series.error().message);
  PooledSeries pooled{std::move(*series), std::nullopt};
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
  // --resample: the series becomes the bins, a regular grid.
  std::vector<ResampledSeries> bins;
  if (resample_s) {
    auto r = resample_columns(files, pooled, *resample_s);
    if (!r) return fail(r.error().message);
    bins = std::move(*r);
    if (!quiet) {
      fmt::print(stderr, "gyro-report allan: {}\n", resample_line(*pooled.resample));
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
        name_list(files), sampling.accepted_p01_step_s, sampling.accepted_p99_step_s, sampling.median_step_s,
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
  auto fitted = fit_columns(files, pooled, bins, *settings, filter, below_bend);
  if (!fitted) return fail_short(fitted.error().message);
  const std::vector<ColumnResult>& results = *fitted;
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

  std::string stdout_text = allan_text(files, pooled, results, opt.confidence);
  // Kalibr's imu.yaml, before any file is written (a refusal writes none).
  std::string kalibr;
  if (!imu.kalibr_path.empty()) {
    auto y = kalibr_yaml(gyro_axes(results), accel_axes(results), results.front().curve.tau0_s, imu.rostopic,
                         imu.axes == "mean" ? KalibrAxes::mean : KalibrAxes::worst, name_list(files));
    if (!y) {
      return fail(
          fmt::format("--kalibr {}: {}; record every channel with 'gyro-capture stream --channels "
                      "gx,gy,gz,ax,ay,az,temp'",
                      imu.kalibr_path, y.error().message));
    }
    kalibr = std::move(*y);
  }
  if (const std::string& json_path = args.json_path; !json_path.empty()) {
    std::string json = allan_json(files, pooled, results, opt, args.taus);
    if (json_path == "-") {
      stdout_text = std::move(json);
    } else if (auto w = write_output(json_path, json); !w) {
      return fail(w.error().message);
    }
  }
  if (settings->plot_format) {
    for (const auto& [path, plot] : allan_figures(results, args.plot_path, opt.confidence)) {
      auto bytes = render(plot, *settings->plot_format);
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
  app.add_option(
         "--edf-noise", edf_noise,
         "noise type the EDF (and so the intervals and the fit's weights) assumes at every tau: auto "
         "(the fit weighs by the curve's local slope; the column then shows the fitted term that "
         "dominates each tau), white_phase, flicker_phase, white_rate, flicker_rate, random_walk_rate")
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
