// replay_protocol_command.cpp: see replay_protocol_command.h.
#include "replay_protocol_command.h"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>
#include <utility>

#include "allan_fit_window.h"
#include "cli_subcommand.h"
#include "escape.h"
#include "gyro/campaign.h"
#include "gyro/log.h"
#include "gyro/name_list.h"
#include "gyro/rate_log.h"
#include "gyro/recording_reader.h"
#include "gyro/resample.h"
#include "gyro/sampling.h"
#include "gyro/text_escape.h"
#include "gyro_apps/comma_list.h"
#include "gyro_apps/command_line.h"
#include "gyro_apps/exit_code.h"
#include "json_output.h"
#include "paper_figures.h"
#include "plot_renderer.h"
#include "recommend_command.h"
#include "report.h"
#include "report_command.h"

namespace gyro::report {

namespace {

constexpr const char* kHelp =
    R"(gyro-report replay-protocol: the paper's campaign run on a still rate recording.

Record the raw rate of a still sensor once (gyro-capture stream: an hour at
1 kHz), then run the paper's protocol on the recording itself, many times
over. Each virtual run takes N samples --calibration-interval-ms apart as
its bias (their exact integer sum, as the firmware's), integrates every
later sample with the firmware's own integer accumulator (the integrator
the firmware compiles, gyro/yaw_integrator.h), reads the yaw --readings
times --interval-ms apart from the end of the calibration on, converted as
the frame does (--frame extended: micro-degrees, what gyro-capture reads
from this firmware; paper: binary16), and fits |yaw| against time as a live
run's log is fitted. Windows follow each other without overlap
(independent runs; --overlap half: twice the runs, neighbours sharing half
their samples, so the standard error is no longer that of independent
runs). A window holding a lost slot (a NaN rate) or a gap in the timestamps
is skipped and counted, never bridged; windows never span two files.

Input: the firmware's rate stream (docs/formats.md), or any CSV with the
columns t_s and rate_dps on a regular grid (the step: '# interval_us:' or
the median step; a row off the grid is an error: resample it, --resample).
Rates become LSB at '# sensitivity_lsb_per_dps:' (default 131, FS_SEL 0).
Another logger's recording, as allan reads it: --time-column NAME (default
t_s, any epoch), --time-unit s|ms|us|ns, --rate-column NAME (one column
here) and --rate-unit deg/s|rad/s|lsb:SCALE (the sensitivity is SCALE, one
of FS_SEL 0..3's, else 131); any of them reads every FILE so. --resample S
(seconds, whole microseconds) averages the rate into bins of S on a uniform
grid from each file's first timestamp (gyro/resample.h, as allan
--resample): the bins are the slots, an empty bin a gap slot, never filled.
The calibration interval must be a multiple of the step (the error lists
the possible ones).

Printed: the paper's tables, one per N (a row a run: intercept, slope, R^2,
the run's source = file and window), Average, Standard error and maximum
rows, the summary over N and the reductions; then per N the windows, the
skipped ones, and the maximum over R rounds (--rounds, the paper's 5): the
largest slope of each group of R consecutive runs, their mean +- standard
error (what a live campaign of R rounds shows as its maximum). An N whose
run is longer than the record says so and has no table. --json writes the
campaign JSON of docs/formats.md under "report" with the replay's part
under "replay".

--predict adds what 'gyro-report predict' expects for the same protocol
(N, calibration interval, readings, reading interval, R) from the noise
terms fitted to these very recordings (the model judged against the data):
by default allan's fit, computed here as 'gyro-report allan FILE... --json'
with its defaults would (the same columns, units and --resample), its
source saying fitted (FILE...); or from --allan-json FILE (the terms of
another allan run), or --rig-model: a table after the summary and
"prediction" in the JSON. --plots DIR writes average_slope (Fig. 8: the
replayed mean +- standard error against N, in the predicted band of a mean
over as many runs) and max_slope (Fig. 9: the mean of the groups' maxima,
in the predicted 10-90 % band of the maximum over R rounds), in each format
of --plot-format; it implies --predict.

Examples:
  gyro-capture stream --port /dev/ttyUSB0 --stream-interval-us 1000 --seconds 3600 --out still.csv
  gyro-report replay-protocol still.csv
  gyro-report replay-protocol still.csv --samples 10,100,1000 --json replay.json
  gyro-report replay-protocol still.csv --plots figures
  gyro-report replay-protocol imu.csv --time-column stamp --time-unit ms --rate-column gz --rate-unit rad/s
  gyro-report replay-protocol pc_logger.csv --resample 0.005 --calibration-interval-ms 5)";

Error bad(std::string m) { return Error{Errc::invalid_argument, std::move(m)}; }

/// FS_SEL of a sensitivity (LSB per deg/s), if it is one of the four.
std::optional<std::uint8_t> fs_sel_of(double lsb_per_dps) {
  const double table[] = {131.0, 65.5, 32.8, 16.4};
  for (std::uint8_t i = 0; i < 4; ++i)
    if (std::fabs(lsb_per_dps - table[i]) <= 0.01) return i;
  return std::nullopt;
}

std::string yaw_name(ReplayYaw y) { return y == ReplayYaw::binary16 ? "paper" : "extended"; }

/// `resampled`: the slots are --resample's bins.
std::string replay_text(const ReplayResult& r, const std::vector<RateSeries>& series, const ReplayProtocol& p,
                        bool resampled, int decimals) {
  std::string t = "\nreplay:";
  for (const RateSeries& s : series) {
    t += fmt::format("\n  {}: {} {} of {:g} ms ({:.1f} s), {} lost, {} in gaps", escape_control(s.source),
                     s.raw_lsb.size(), resampled ? "slots (--resample bins)" : "slots", s.step_us / 1000.0,
                     static_cast<double>(s.raw_lsb.size()) * s.step_us * 1e-6, s.lost_slots, s.gap_slots);
  }
  t += fmt::format("\n  protocol: N samples {:g} ms apart, {} readings {:g} ms apart, {} frame, overlap {}\n",
                   p.calibration_interval_us / 1000.0, p.readings, p.reading_interval_us / 1000.0,
                   yaw_name(p.yaw), p.overlap == ReplayOverlap::half ? "half" : "none");
  t += fmt::format("{:>8} {:>10} {:>8} {:>8} {:>6} {:>8} {:>24}\n", "N", "window_s", "windows", "skipped",
                   "runs", "groups", fmt::format("max_over_{}_rounds", p.rounds));
  for (const ReplayCondition& c : r.conditions) {
    std::string max = "-";
    if (c.max_over_rounds_mean_dps) {
      max = fmt::format("{:.{}f}", *c.max_over_rounds_mean_dps, decimals);
      if (c.max_over_rounds_se_dps) max += fmt::format(" +- {:.{}f}", *c.max_over_rounds_se_dps, decimals);
    }
    t += fmt::format("{:>8} {:>10.3f} {:>8} {:>8} {:>6} {:>8} {:>24}\n", c.samples, c.window_s, c.windows,
                     c.skipped_windows, c.runs.size(), c.groups.size(), max);
  }
  for (const ReplayCondition& c : r.conditions)
    if (!c.too_short.empty()) t += "  " + c.too_short + "\n";
  t += "slopes in deg/s; skipped: windows holding a lost slot or a gap\n";
  return t;
}

nlohmann::ordered_json replay_json(const ReplayResult& r, const std::vector<RateSeries>& series,
                                   const ReplayProtocol& p, bool resampled) {
  using nlohmann::ordered_json;
  ordered_json files = ordered_json::array();
  for (const RateSeries& s : series) {
    files.push_back({{"file", s.source},
                     {"step_us", s.step_us},
                     {"slots", s.raw_lsb.size()},
                     {"lost_slots", s.lost_slots},
                     {"gap_slots", s.gap_slots},
                     {"resample_s", resampled ? ordered_json(s.step_us * 1e-6) : ordered_json(nullptr)}});
  }
  ordered_json conditions = ordered_json::array();
  for (const ReplayCondition& c : r.conditions) {
    ordered_json maxima = ordered_json::array();
    for (const auto& g : c.groups) maxima.push_back(g.max_slope_dps);
    conditions.push_back({{"samples", c.samples},
                          {"window_s", c.window_s},
                          {"windows", c.windows},
                          {"skipped_windows", c.skipped_windows},
                          {"runs", c.runs.size()},
                          {"run_start_s", c.run_start_s},
                          {"max_over_rounds",
                           {{"rounds", p.rounds},
                            {"groups", c.groups.size()},
                            {"mean_slope_dps", json_or_null(c.max_over_rounds_mean_dps)},
                            {"standard_error_slope_dps", json_or_null(c.max_over_rounds_se_dps)},
                            {"group_max_slope_dps", std::move(maxima)}}},
                          {"too_short", c.too_short.empty() ? ordered_json(nullptr) : ordered_json(c.too_short)}});
  }
  ordered_json j;
  j["files"] = std::move(files);
  j["protocol"] = {{"samples", p.samples},
                   {"readings", p.readings},
                   {"reading_interval_s", p.reading_interval_us * 1e-6},
                   {"calibration_interval_s", p.calibration_interval_us * 1e-6},
                   {"overlap", p.overlap == ReplayOverlap::half ? "half" : "none"},
                   {"frame", std::string(yaw_name(p.yaw))},
                   {"rounds", p.rounds}};
  j["conditions"] = std::move(conditions);
  return j;
}

/// The campaign Fig. 9 shows: each N's maximum the mean of its groups'
/// maxima (the maximum over R rounds; all runs' maximum when there is no
/// whole group).
Campaign with_max_over_rounds(Campaign c, const ReplayResult& r) {
  for (Condition& cond : c.conditions)
    for (const ReplayCondition& rc : r.conditions)
      if (rc.samples == cond.samples && rc.max_over_rounds_mean_dps)
        cond.max_slope_dps = *rc.max_over_rounds_mean_dps;
  return c;
}

/// The prediction as `gyro-report predict` computes it for this protocol;
/// `fitted` the terms fitted to the recordings (null: --allan-json,
/// --rig-model).
Result<ReportPrediction> predict_replay(const ReplayRequest& req, const ReplayProtocol& p, const Campaign& c,
                                        const NoiseTerms* fitted) {
  ReportPredictionOptions po;
  po.allan_json = req.allan_json;
  po.rig_model = req.rig_model;
  if (fitted) {
    po.fitted_terms = *fitted;
    po.fitted_from = name_list(req.paths);
  }
  po.rounds = p.rounds;
  po.seed = req.seed;
  po.sample_interval_s = p.calibration_interval_us * 1e-6;
  po.readings = p.readings;
  po.reading_interval_s = p.reading_interval_us * 1e-6;
  po.reading_interval_from_logs = true;  // the protocol replayed, not a default
  std::vector<int> ns;
  for (const Condition& cond : c.conditions) ns.push_back(cond.samples);
  return predict_for_report(po, ns);
}

/// Fig. 8 and 9 with the prediction: on Fig. 8 the band of a mean over as
/// many runs as each N has (mean +- sd / sqrt(runs)), on Fig. 9 the band of
/// the maximum over R rounds.
std::vector<Figure> replay_figures(const Campaign& c, const ReplayResult& r, const ReportPrediction& pred) {
  std::vector<Figure> figs = campaign_figures(with_max_over_rounds(c, r), {});
  PredictionOverlay mean = prediction_overlay(pred);
  mean.expected_max_dps.clear();  // Fig. 9 gets its own overlay below
  std::size_t fewest = 0;
  for (std::size_t i = 0; i < pred.rows.size() && i < c.conditions.size(); ++i) {
    const auto& row = pred.rows[i];
    const std::size_t runs = c.conditions[i].runs.size();
    fewest = i == 0 ? runs : std::min(fewest, runs);
    if (row.closed_form_sd_dps) {
      const double half = *row.closed_form_sd_dps / std::sqrt(static_cast<double>(runs));
      mean.mean_low_dps[i] = row.closed_form_mean_dps - half;
      mean.mean_high_dps[i] = row.closed_form_mean_dps + half;
    }
  }
  mean.rounds = static_cast<int>(fewest);
  overlay_prediction(figs, mean);
  PredictionOverlay max = prediction_overlay(pred);
  max.mean_dps.clear();  // Fig. 8 has its band already
  overlay_prediction(figs, max);
  return figs;
}

Result<std::uint32_t> whole_us(double ms, std::string_view what) {
  const double us = ms * 1000.0;
  if (!(us >= 1.0) || us > 4.0e9 || std::fabs(us - std::nearbyint(us)) > 1e-6)
    return bad(fmt::format("{}: {} ms is not a positive whole number of microseconds", what, ms));
  return static_cast<std::uint32_t>(std::nearbyint(us));
}

struct Args {
  ReplayRequest req;
  std::string samples = "10,50,100,500,1000";
  double interval_ms = 15.0;
  double calibration_interval_ms = 5.0;
  std::string overlap = "none";
  std::string frame = "extended";
  bool quiet = false;
  /// Another logger's recording: any of these given reads every file as one.
  std::string time_column, time_unit, rate_column, rate_unit;
  std::optional<std::string> resample;  ///< --resample S, as given
};

/// The layout --time-column, --time-unit, --rate-column and --rate-unit ask
/// for (nullopt when none is given), or what is wrong with them (allan's
/// messages; one rate column here).
Result<std::optional<RecordingLayout>> recording_layout(const Args& a) {
  if (a.time_column.empty() && a.time_unit.empty() && a.rate_column.empty() && a.rate_unit.empty())
    return std::optional<RecordingLayout>{};
  RecordingLayout layout;
  if (!a.time_column.empty()) layout.time_column = a.time_column;
  if (!a.time_unit.empty()) {
    auto u = parse_time_unit(a.time_unit);
    if (!u) return bad("--time-unit: " + u.error().message);
    layout.time_unit = *u;
  }
  if (!a.rate_column.empty()) {
    if (a.rate_column.find(',') != std::string::npos)
      return bad(
          fmt::format("--rate-column: '{}': replay-protocol replays one rate column (NAME); run it once "
                      "per column",
                      a.rate_column));
    layout.rate_columns = {a.rate_column};
  }
  if (layout.rate_columns.front() == layout.time_column)
    return bad(fmt::format("--rate-column: '{}' is the time column", layout.time_column));
  if (!a.rate_unit.empty()) {
    auto u = parse_rate_unit(a.rate_unit);
    if (!u) return bad("--rate-unit: " + u.error().message);
    layout.rate_unit = *u;
  }
  return std::optional<RecordingLayout>{std::move(layout)};
}

/// --resample S as whole microseconds (the series' step), or what is wrong.
Result<std::optional<std::uint32_t>> resample_us(const std::optional<std::string>& text) {
  if (!text) return std::optional<std::uint32_t>{};
  const auto s = parse_log_number(*text);
  if (!s || !(*s > 0.0))
    return bad(fmt::format(
        "--resample: the bin length S must be a positive, finite number of seconds (e.g. 0.2), got '{}'",
        escape_control(*text)));
  const double us = *s * 1e6;
  if (us < 1.0 || us > 60.0e6 || std::fabs(us - std::nearbyint(us)) > 1e-6 * std::max(1.0, us))
    return bad(
        fmt::format("--resample: {} s is not a whole number of microseconds in 1 us..60 s (the replay's "
                    "slots are whole microseconds)",
                    escape_control(*text)));
  return std::optional<std::uint32_t>{static_cast<std::uint32_t>(std::nearbyint(us))};
}

int run_command(const Args& a) {
  constexpr std::string_view cmd = "replay-protocol";
  auto usage = [&](const std::string& m) { return apps::usage_error(fmt::format("gyro-report {}", cmd), m); };
  ReplayRequest req = a.req;
  req.protocol.samples.clear();
  for (const std::string_view item : apps::split_comma_list(a.samples)) {
    const auto v = parse_log_number(item);
    if (!v || *v != std::floor(*v) || *v < 1 || *v > 65535)
      return usage(fmt::format("--samples: '{}' is not a whole N in 1..65535", item));
    req.protocol.samples.push_back(static_cast<int>(*v));
  }
  auto ri = whole_us(a.interval_ms, "--interval-ms");
  if (!ri) return usage(ri.error().message);
  auto ci = whole_us(a.calibration_interval_ms, "--calibration-interval-ms");
  if (!ci) return usage(ci.error().message);
  req.protocol.reading_interval_us = *ri;
  req.protocol.calibration_interval_us = *ci;
  req.protocol.overlap = a.overlap == "half" ? ReplayOverlap::half : ReplayOverlap::none;
  req.protocol.yaw = a.frame == "paper" ? ReplayYaw::binary16 : ReplayYaw::micro_degrees;
  auto layout = recording_layout(a);
  if (!layout) return usage(layout.error().message);
  req.input.layout = std::move(*layout);
  auto bin_us = resample_us(a.resample);
  if (!bin_us) return usage(bin_us.error().message);
  req.input.resample_us = *bin_us;
  const bool quiet = a.quiet;
  auto text = run_replay_protocol(req, [quiet](const std::string& line) {
    if (!quiet) fmt::print(stderr, "gyro-report replay-protocol: {}\n", escape_control(line));
  });
  if (!text) {
    fmt::print(stderr, "gyro-report {}: error: {}\n", cmd, escape_control(text.error().message));
    return exit_code::failed;
  }
  if (auto w = write_output("-", *text); !w) {
    fmt::print(stderr, "gyro-report {}: error: {}\n", cmd, escape_control(w.error().message));
    return exit_code::failed;
  }
  return exit_code::ok;
}

}  // namespace

Result<RateSeries> load_rate_series(const std::filesystem::path& path, const RateInput& input,
                                    std::uint8_t& fs_sel, RateRecording* rows) {
  const std::string source = path.string();
  double lsb_per_dps = 131.0;
  std::optional<RateLogReader> rate_reader;
  std::optional<RecordingReader> recording_reader;
  if (input.layout) {
    auto r = RecordingReader::open(path, *input.layout);
    if (!r) return std::move(r).error();
    recording_reader.emplace(std::move(*r));
    if (input.layout->rate_unit.kind == RateUnit::Kind::lsb) {
      lsb_per_dps = input.layout->rate_unit.lsb_per_dps;
      if (!fs_sel_of(lsb_per_dps))
        return bad(
            fmt::format("{}: --rate-unit {} is none of FS_SEL 0..3's sensitivities (131, 65.5, 32.8, "
                        "16.4): the firmware's integrator needs one of them",
                        source, rate_unit_name(input.layout->rate_unit)));
    }
  } else {
    auto r = RateLogReader::open(path);
    if (!r) {
      Error e = std::move(r).error();
      if (e.code == Errc::missing_metadata)
        e.message +=
            "; for another logger's recording name its columns with --time-column and --rate-column (and "
            "their units with --time-unit and --rate-unit)";
      return e;
    }
    rate_reader.emplace(std::move(*r));
    if (auto s = rate_reader->info().get("sensitivity_lsb_per_dps")) {
      const auto v = parse_log_number(*s);
      if (!v || !fs_sel_of(*v))
        return bad(
            fmt::format("{}: sensitivity_lsb_per_dps '{}' is none of FS_SEL 0..3's (131, 65.5, 32.8, "
                        "16.4): the firmware's integrator needs one of them",
                        source, *s));
      lsb_per_dps = *v;
    }
  }
  fs_sel = *fs_sel_of(lsb_per_dps);
  std::optional<double> interval_us = rate_reader ? rate_reader->interval_us() : std::nullopt;
  if (rows) {
    *rows = RateRecording{};
    rows->interval_us = interval_us;
  }
  std::optional<std::uint32_t> step_us = input.resample_us;
  if (!step_us && interval_us) step_us = static_cast<std::uint32_t>(std::llround(*interval_us));
  // The rows go straight into the series when its step is known and the
  // rows are its slots; else they are held (the median step, the bins).
  const bool direct = step_us && !input.resample_us;
  std::vector<double> t_buf, rate_buf;
  std::optional<RateSeriesBuilder> b;
  if (direct) b.emplace(source, *step_us, lsb_per_dps);
  auto take = [&](double t, double rate) -> Result<void> {
    if (rows) {
      rows->t_s.push_back(t);
      rows->rate_dps.push_back(rate);
    }
    if (b) return b->add(t, rate);
    t_buf.push_back(t);
    rate_buf.push_back(rate);
    return {};
  };
  for (;;) {
    if (rate_reader) {
      auto batch = rate_reader->next_batch();
      if (!batch) return std::move(batch).error();
      if (batch->empty()) break;
      for (const RateRow& row : *batch)
        if (auto r = take(row.t_s, row.rate_dps); !r) return std::move(r).error();
    } else {
      auto batch = recording_reader->next_batch();
      if (!batch) return std::move(batch).error();
      if (batch->rows() == 0) break;
      for (std::size_t i = 0; i < batch->rows(); ++i)
        if (auto r = take(batch->t_s[i], batch->rate_dps(i, 0)); !r) return std::move(r).error();
    }
  }
  if (input.resample_us) {
    if (t_buf.empty()) return bad(fmt::format("{}: no rows", source));
    const double bin_s = *input.resample_us * 1e-6;
    auto bins = resample_rate(t_buf, rate_buf, bin_s);
    if (!bins) return bad(fmt::format("{}: {}", source, bins.error().message));
    if (bins->stats.grids > 1)
      return bad(
          fmt::format("{}: a timestamp that is not finite or goes backwards restarts the --resample grid: "
                      "split the file there",
                      source));
    b.emplace(source, *input.resample_us, lsb_per_dps);
    // A run of empty bins is one NaN entry: left out, its bins are gap slots.
    for (std::size_t i = 0; i < bins->value.size(); ++i) {
      if (bins->count[i] == 0 || !std::isfinite(bins->value[i])) continue;
      if (auto r = b->add(bins->t_s[i], bins->value[i]); !r) return std::move(r).error();
    }
  } else if (!b) {
    const SamplingStats st = measure_sampling(t_buf, 2.0);
    if (!(st.median_step_s > 0) || st.median_step_s * 1e6 > 4.0e9)
      return bad(fmt::format("{}: fewer than 2 increasing timestamps: no step to replay on", source));
    b.emplace(source, static_cast<std::uint32_t>(std::max(1.0, std::nearbyint(st.median_step_s * 1e6))),
              lsb_per_dps);
    for (std::size_t i = 0; i < t_buf.size(); ++i)
      if (auto r = b->add(t_buf[i], rate_buf[i]); !r) return std::move(r).error();
  }
  if (b->rows() == 0) return bad(fmt::format("{}: no rows", source));
  return b->finish();
}

Result<std::string> run_replay_protocol(const ReplayRequest& req,
                                        const std::function<void(const std::string&)>& note) {
  if (req.paths.empty()) return bad("no recording given: replay-protocol FILE...");
  std::vector<RateSeries> series;
  ReplayProtocol protocol = req.protocol;
  // The prediction's terms fitted here unless given: the rows kept for it.
  const bool fit_here = (req.predict || !req.plots_dir.empty()) && req.allan_json.empty() && !req.rig_model;
  std::vector<RateRecording> rows(fit_here ? req.paths.size() : 0);
  for (std::size_t i = 0; i < req.paths.size(); ++i) {
    std::uint8_t fs = 0;
    auto s = load_rate_series(req.paths[i], req.input, fs, fit_here ? &rows[i] : nullptr);
    if (!s) return std::move(s).error();
    if (i > 0 && fs != protocol.fs_sel)
      return bad(fmt::format("{}: another sensitivity than {}; replay recordings of one FS_SEL together",
                             req.paths[i], req.paths[0]));
    protocol.fs_sel = fs;
    series.push_back(std::move(*s));
  }
  auto r = replay_protocol(series, protocol);
  if (!r) return std::move(r).error();
  std::vector<RunFit> runs;
  for (const ReplayCondition& c : r->conditions) {
    if (!c.too_short.empty())
      note(c.too_short);
    else if (c.runs.empty())
      note(fmt::format("N = {}: every one of its {} windows holds a lost slot or a gap: no run", c.samples,
                       c.windows));
    runs.insert(runs.end(), c.runs.begin(), c.runs.end());
  }
  if (runs.empty()) return bad("no N has a run: the record is too short or every window holds a gap");
  auto campaign = build_campaign(std::move(runs));
  if (!campaign) return std::move(campaign).error();
  OutputOptions opt;
  opt.decimals = req.decimals;
  std::vector<PlotFormat> formats;
  if (!req.plots_dir.empty()) {
    auto f = parse_plot_formats(req.plot_formats);
    if (!f) return std::move(f).error();
    formats = std::move(*f);
  }
  std::optional<ReportPrediction> prediction;
  if (req.predict || !req.plots_dir.empty()) {
    std::optional<NoiseFit> fit;
    if (fit_here) {
      const std::optional<double> bin_s =
          req.input.resample_us ? std::optional<double>(*req.input.resample_us * 1e-6) : std::nullopt;
      // The filter the files state, taken as allan takes it.
      auto filter = fit_filter(req.paths, FilterArgs{});
      if (!filter) return std::move(filter).error();
      auto f = fit_rate_noise(rows, bin_s, *filter, name_list(req.paths));
      if (!f) {
        Error e = std::move(f).error();
        e.message += "; for the prediction give the terms with --allan-json FILE, or --rig-model";
        return e;
      }
      fit = std::move(*f);
      rows.clear();
    }
    auto pr = predict_replay(req, protocol, *campaign, fit ? &fit->terms : nullptr);
    if (!pr) return std::move(pr).error();
    prediction = std::move(*pr);
  }
  std::string text = format_text(*campaign, opt) +
                     replay_text(*r, series, protocol, req.input.resample_us.has_value(), req.decimals);
  if (prediction)
    text += "\n" + prediction_text(with_max_over_rounds(*campaign, *r), *prediction, req.decimals);
  nlohmann::ordered_json doc;
  doc["replay"] = replay_json(*r, series, protocol, req.input.resample_us.has_value());
  doc["report"] = campaign_json(*campaign, opt);
  if (prediction) doc["prediction"] = prediction_json(*prediction);
  const std::string json = json_text(doc);
  if (!req.plots_dir.empty()) {
    auto written = write_figures(req.plots_dir, replay_figures(*campaign, *r, *prediction), formats);
    if (!written) return std::move(written).error();
    note(fmt::format("wrote {} figure files into {}", written->size(), req.plots_dir));
  }
  const std::pair<const std::string*, std::string> outputs[] = {
      {&req.json_path, json}, {&req.markdown_path, format_markdown(*campaign, opt)}};
  for (const auto& [path, out] : outputs) {
    if (path->empty()) continue;
    if (*path == "-") {
      text = out;
    } else if (auto w = write_output(*path, out); !w) {
      return std::move(w).error();
    }
  }
  return text;
}

apps::Subcommand add_replay_protocol_command(CLI::App& parent) {
  CLI::App& app = subcommand(parent, "replay-protocol", kHelp, 34);
  auto a = std::make_shared<Args>();
  app.add_option("FILE", a->req.paths,
                 "rate recordings (gyro-capture stream, CSV with t_s,rate_dps, or another logger's with "
                 "--time-column, --rate-column)")
      ->required();
  app.add_option("--samples", a->samples, "the N to replay, comma-separated")->capture_default_str();
  app.add_option("--readings", a->req.protocol.readings, "yaw readings per run")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000000));
  app.add_option("--interval-ms", a->interval_ms, "spacing of the readings, ms")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--calibration-interval-ms", a->calibration_interval_ms,
                 "spacing of the N calibration samples, ms (a multiple of the recording's step)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--overlap", a->overlap, "windows: none (independent runs) or half")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "half"}));
  app.add_option("--frame", a->frame, "yaw conversion: extended (micro-degrees) or paper (binary16)")
      ->capture_default_str()
      ->check(CLI::IsMember({"extended", "paper"}));
  app.add_option("--rounds", a->req.protocol.rounds, "R of the maximum over R rounds")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--target-deg", a->req.protocol.target_deg, "the angle the sensor should report, deg")
      ->capture_default_str();
  app.add_option("--json", a->req.json_path, "write the JSON (replay + report) to FILE, '-' for stdout")
      ->type_name("FILE|-");
  app.add_option("--markdown", a->req.markdown_path, "write the tables as Markdown to FILE, '-' for stdout")
      ->type_name("FILE|-");
  app.add_option("--decimals", a->req.decimals, "decimals in the text tables")
      ->capture_default_str()
      ->check(CLI::Range(0, 17));
  app.add_flag("--predict", a->req.predict,
               "the slopes 'gyro-report predict' expects for this protocol, beside the replayed ones");
  app.add_option(
         "--allan-json", a->req.allan_json,
         "--predict, --plots: noise terms from 'gyro-report allan --json' FILE (default: fitted here to "
         "the recordings, as allan fits them)")
      ->type_name("FILE");
  app.add_flag("--rig-model", a->req.rig_model, "--predict, --plots: the virtual rig's sensor model");
  app.add_option("--seed", a->req.seed, "--predict, --plots: Monte Carlo seed (run r uses seed + r)")
      ->capture_default_str();
  auto* plots = app.add_option("--plots", a->req.plots_dir,
                               "write Fig. 8 and 9 (replayed slopes with the prediction's bands) into DIR")
                    ->type_name("DIR");
  app.add_option("--plot-format", a->req.plot_formats,
                 "figure formats for --plots, comma-separated: png, svg, pdf")
      ->capture_default_str()
      ->needs(plots);
  app.add_option("--time-column", a->time_column,
                 "another logger's recording: the time column's name in its header row (default t_s)")
      ->type_name("NAME");
  app.add_option("--time-unit", a->time_unit,
                 "the time column's unit: s, ms, us or ns (default s), counted from any epoch")
      ->type_name("s|ms|us|ns");
  app.add_option("--rate-column", a->rate_column, "the one rate column to replay (default rate_dps)")
      ->type_name("NAME");
  app.add_option("--rate-unit", a->rate_unit,
                 "the rate column's unit: deg/s, rad/s or lsb:SCALE, SCALE in LSB per deg/s (default deg/s)")
      ->type_name("deg/s|rad/s|lsb:SCALE");
  app.add_option_function<std::string>(
         "--resample", [a](const std::string& v) { a->resample = v; },
         "average the rate into bins of S seconds (whole microseconds) on a uniform grid from each file's "
         "first timestamp: the bins are the slots, an empty bin a gap; for irregular timestamps")
      ->type_name("S");
  app.add_flag("-q,--quiet", a->quiet, "no notes on stderr (errors are still printed)");
  return {&app, [a] { return run_command(*a); }};
}

}  // namespace gyro::report
