// gyro-report's main command (see report_command.h): the inputs read, the
// prediction computed and every output written, in the order main.cpp
// always had them (notes in the same places).
#include "report_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <system_error>
#include <utility>

#include "gyro/text_escape.h"
#include "html.h"
#include "json_output.h"
#include "svg_markup.h"

namespace gyro::report {
namespace {

/// Where the reading interval of `p` came from, in a few words.
std::string reading_interval_text(const ReportPrediction& p) {
  return p.reading_interval_from_logs ? "the logs' interval_ms"
                                      : "the paper's interval; " + p.reading_interval_note;
}

/// Outputs that go to stdout ('-').
int outputs_to_stdout(const ReportRequest& req) {
  int n = 0;
  for (const std::string* p : {&req.json_path, &req.csv_path, &req.markdown_path}) n += *p == "-" ? 1 : 0;
  return n;
}

/// Progress is worth a terminal's while for many logs (>= 20) or a few
/// large ones (> 64 MiB in total).
bool progress_worth_showing(const std::vector<std::filesystem::path>& logs) {
  if (logs.size() >= 20) return true;
  std::uintmax_t total = 0;
  for (const auto& p : logs) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(p, ec);
    if (!ec) total += size;
  }
  return total > (64u << 20);
}

}  // namespace

std::optional<std::string> usage_problem(const ReportRequest& req) {
  if (req.rounds_path.empty() && req.paths.empty()) return "give at least one PATH (or --rounds FILE.csv)";
  if (!req.rounds_path.empty() && !req.paths.empty()) return "--rounds takes no PATH arguments";
  if (!req.rounds_path.empty() && (req.include_partial || req.target_deg != 0.0)) {
    return "--include-partial and --target-deg apply to logs, not to --rounds";
  }
  if (!std::isfinite(req.target_deg)) return "--target-deg must be a finite angle in degrees";
  if (outputs_to_stdout(req) > 1) return "only one of --json, --csv, --markdown can write to stdout ('-')";
  if (auto formats = parse_plot_formats(req.plot_formats); !formats) return formats.error().message;
  if (req.html_path == "-") return "--html needs a FILE (not '-')";
  return std::nullopt;
}

std::string prediction_text(const Campaign& c, const ReportPrediction& p, int d) {
  std::string t = fmt::format("\nPrediction ({}: {}), slopes in deg/s\n", p.model, escape_control(p.source));
  auto band = [d](std::optional<double> lo, std::optional<double> hi) {
    return lo && hi ? fmt::format("{:.{}f}..{:.{}f}", *lo, d, *hi, d) : std::string("-");
  };
  t +=
      fmt::format("{:>8} {:>16} {:>16} {:>16} {:>16} {:>18} {:>16}\n", "N", "measured_average",
                  "predicted_mean", "mean_band", "measured_max", fmt::format("predicted_max_of_{}", p.rounds),
                  fmt::format("max_band_{:.0f}_{:.0f}", 100 * p.max_band_low_probability,
                              100 * p.max_band_high_probability));
  for (const auto& cond : c.conditions) {
    for (const auto& r : p.rows) {
      if (r.samples != cond.samples) continue;
      t += fmt::format("{:>8} {:>16.{}f} {:>16.{}f} {:>16} {:>16.{}f} {:>18} {:>16}\n", cond.samples,
                       cond.average.slope_dps, d, r.closed_form_mean_dps, d,
                       band(r.mean_band_low_dps, r.mean_band_high_dps), cond.max_slope_dps, d,
                       r.mc_expected_max_dps ? fmt::format("{:.{}f}", *r.mc_expected_max_dps, d) : "-",
                       band(r.max_band_low_dps, r.max_band_high_dps));
    }
  }
  t += fmt::format(
      "predicted mean: closed form{}; mean_band: mean +- 1 standard error of a {}-round average (sd of one "
      "run / sqrt({})), holds the average with 68 %; maximum: Monte Carlo, {} runs{}, seed {}, max_band its "
      "{:.0f} % to {:.0f} % quantiles, holds the maximum with {:.0f} % (+- {:.3f} / {:.3f} at its edges, 1 "
      "sd); "
      "bias samples {:.4g} ms apart, {} readings {:.4g} ms apart ({})\n",
      p.approximate ? " (approximate: bias instability as a random constant)" : "", p.rounds, p.rounds,
      p.mc_runs, p.mc_runs_automatic ? " (enough for that band)" : " (--predict-runs)", p.seed,
      100 * p.max_band_low_probability, 100 * p.max_band_high_probability,
      100 * (p.max_band_high_probability - p.max_band_low_probability), p.max_band_low_coverage_sd,
      p.max_band_high_coverage_sd, p.sample_interval_s * 1e3, p.readings, p.reading_interval_s * 1e3,
      escape_control(reading_interval_text(p)));  // the note quotes the logs' interval_ms
  t += "max_band edges' Monte Carlo standard errors (deg/s):";
  for (const auto& r : p.rows) {
    if (r.max_band_low_se_dps && r.max_band_high_se_dps)
      t += fmt::format(" N={} {:.2g}/{:.2g}", r.samples, *r.max_band_low_se_dps, *r.max_band_high_se_dps);
  }
  t += "\n";
  return t;
}

std::string report_json(const Campaign& c, const OutputOptions& opt, const ReportPrediction* p) {
  nlohmann::ordered_json doc = campaign_json(c, opt);
  if (p) doc["prediction"] = prediction_json(*p);
  return json_text(doc);
}

PredictionOverlay prediction_overlay(const ReportPrediction& p) {
  PredictionOverlay overlay;
  overlay.model = p.model;
  overlay.rounds = p.rounds;
  overlay.max_low_probability = p.max_band_low_probability;
  overlay.max_high_probability = p.max_band_high_probability;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (const auto& r : p.rows) {
    overlay.samples.push_back(r.samples);
    overlay.mean_dps.push_back(r.closed_form_mean_dps);
    overlay.mean_low_dps.push_back(r.mean_band_low_dps.value_or(kNaN));
    overlay.mean_high_dps.push_back(r.mean_band_high_dps.value_or(kNaN));
    if (r.mc_expected_max_dps) overlay.expected_max_dps.push_back(*r.mc_expected_max_dps);
    if (r.max_band_low_dps && r.max_band_high_dps) {
      overlay.max_low_dps.push_back(*r.max_band_low_dps);
      overlay.max_high_dps.push_back(*r.max_band_high_dps);
    }
  }
  return overlay;
}

Result<std::string> run_report(const ReportRequest& req, Diagnostics diag) {
  const int to_stdout = outputs_to_stdout(req);
  auto formats_parsed = parse_plot_formats(req.plot_formats);
  if (!formats_parsed) return std::move(formats_parsed).error();
  const std::vector<PlotFormat> formats = std::move(*formats_parsed);
  const bool figures_wanted = !req.plots_dir.empty() || !req.html_path.empty();

  std::vector<RunFit> runs;
  std::vector<RunTrace> traces;         // decimated yaw, for Fig. 3-7
  std::vector<RunInterval> intervals;   // each log's interval_ms, for --predict
  std::vector<RunStillness> stillness;  // each log's calibration stillness
  if (!req.rounds_path.empty()) {
    auto read = read_rounds(req.rounds_path);
    if (!read) return std::move(read).error();
    runs = std::move(*read);
  } else {
    auto logs = collect_logs(req.paths, req.include_partial, diag);
    if (!logs) return std::move(logs).error();
    diag.progress = diag.progress && progress_worth_showing(*logs);
    auto fitted = fit_logs(*logs, req.target_deg, diag, figures_wanted ? &traces : nullptr,
                           req.predict ? &intervals : nullptr, &stillness);
    if (!fitted) return std::move(fitted).error();
    runs = std::move(*fitted);
  }

  auto campaign = build_campaign(std::move(runs));
  if (!campaign) return std::move(campaign).error();

  OutputOptions opt;
  opt.decimals = req.decimals;
  opt.with_sources = req.rounds_path.empty();
  const StillnessReview stillness_review = review_stillness(stillness);
  opt.stillness = &stillness_review;
  for (const StillnessVerdict* v : stillness_review.flagged()) {
    diag.note("warning: " + stillness_sentence(*v));
  }

  std::optional<ReportPrediction> prediction;
  if (req.predict) {
    ReportPredictionOptions po;
    po.allan_json = req.allan_json;
    po.rig_model = req.rig_model;
    po.mc_runs = req.predict_runs;
    po.seed = req.seed;
    std::vector<int> ns;
    std::size_t rounds = 1;
    bool uneven = false;
    std::optional<std::uint64_t> fewest_points;  // the readings of the shortest run (logs only)
    for (const auto& cond : campaign->conditions) {
      ns.push_back(cond.samples);
      for (const auto& r : cond.runs) {
        if (r.points) fewest_points = std::min(fewest_points.value_or(*r.points), *r.points);
      }
      uneven = uneven || (rounds > 1 && cond.runs.size() != rounds);
      rounds = std::max(rounds, cond.runs.size());
    }
    po.rounds = static_cast<int>(rounds);
    if (fewest_points && *fewest_points >= 2 && *fewest_points <= 1000000) {
      po.readings = static_cast<int>(*fewest_points);
    }
    if (uneven)
      diag.note(
          fmt::format("note: the N have different numbers of rounds; predicting the maximum of {}", rounds));
    // The readings' spacing: the logs' interval_ms when they all say the same.
    const ReadingIntervalChoice interval = choose_reading_interval(intervals);
    po.reading_interval_s = interval.interval_s;
    po.reading_interval_from_logs = interval.from_logs;
    po.reading_interval_note = interval.note;
    if (!interval.from_logs && req.rounds_path.empty()) diag.note("note: --predict: " + interval.note);
    auto p = predict_for_report(po, ns);
    if (!p) return std::move(p).error();
    prediction = std::move(*p);
  }

  // Files first, stdout last: a failed write leaves no half report on stdout.
  std::string stdout_text = to_stdout == 0 ? format_text(*campaign, opt) : std::string();
  if (prediction && to_stdout == 0) stdout_text += prediction_text(*campaign, *prediction, req.decimals);
  const std::pair<const std::string*, std::string (*)(const Campaign&, const OutputOptions&)> outputs[] = {
      {&req.json_path, &format_json}, {&req.csv_path, &format_csv}, {&req.markdown_path, &format_markdown}};
  for (const auto& [path, format] : outputs) {
    if (path->empty()) continue;
    std::string text = path == &req.json_path
                           ? report_json(*campaign, opt, prediction ? &*prediction : nullptr)
                           : format(*campaign, opt);
    if (*path == "-") {
      stdout_text = std::move(text);
    } else if (auto w = write_output(*path, text); !w) {
      return std::move(w).error();
    }
  }
  if (figures_wanted) {
    std::vector<std::string> notes;
    if (!req.rounds_path.empty()) {
      notes.emplace_back(
          "--rounds gives per-round coefficients only: Fig. 3-7 (yaw against time) need the run logs and are "
          "not "
          "drawn; Fig. 8 and 9 are.");
      diag.note("note: " + notes.back());
    }
    auto figures = campaign_figures(*campaign, traces);
    if (prediction) {
      overlay_prediction(figures, prediction_overlay(*prediction));
    }
    if (!req.plots_dir.empty()) {
      auto written = write_figures(req.plots_dir, figures, formats);
      if (!written) return std::move(written).error();
      diag.note(fmt::format("wrote {} figure files into {}", written->size(), req.plots_dir));
    }
    if (!req.html_path.empty()) {
      std::vector<HtmlFigure> inline_figures;
      for (const auto& fig : figures) {
        auto svg = render(fig.plot, PlotFormat::svg);
        if (!svg) return std::move(svg).error();
        inline_figures.push_back({fig.stem, fig.caption, inline_svg(*svg, fig.stem + "-")});
      }
      const std::string page =
          format_html(*campaign, opt, inline_figures, notes, prediction ? &*prediction : nullptr);
      if (auto w = write_output(req.html_path, page); !w) return std::move(w).error();
      diag.note(fmt::format("wrote the HTML report {}", req.html_path));
    }
  }
  return stdout_text;
}

}  // namespace gyro::report
