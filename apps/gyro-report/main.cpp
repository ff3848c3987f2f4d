// gyro-report: the paper's Tables 3-7 from run logs.
//
// Reads run logs (docs/formats.md) or per-round coefficients, fits the
// drift error of every run, groups the runs by N and prints the tables; can
// write the JSON contract (section 3), CSV and Markdown. Exit codes: 0
// success, 1 bad input (the message on stderr), 2 usage error.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "allan_command.h"
#include "figures.h"
#include "gyro/text_escape.h"
#include "gyro_apps/exit_code.h"
#include "html.h"
#include "recommend_command.h"
#include "report.h"
#include "subcommand_util.h"

namespace {

constexpr const char* kDescription = R"(gyro-report: drift-error tables from gyro-drift run logs.

For every run log it fits the drift error |yaw_deg - target| against t_s by
least squares (intercept deg, slope deg/s, R^2), groups the runs by their
'# samples:' metadata (N) and orders them by '# round:' (never by file name),
then prints for each N a table like the paper's Tables 3-7 (one row a round,
then Average and Standard error = sample sd / sqrt(n)), a summary over N
(average slope +- standard error, maximum slope) and the reductions from the
smallest to the largest N.

A PATH is a log file or a directory searched recursively for *.csv; a
*.partial file (a run cut short) is skipped with a note unless
--include-partial.

The tables go to stdout (unless an output below is '-'). --json writes the
contract of docs/formats.md (full double precision; standard_error null
with one run; no reduction with one condition). --csv writes one tidy table:
samples,statistic,round,intercept_deg,slope_deg_per_s,r2,points,source,
to_samples,percent with statistic = run | average | standard_error |
max_slope | average_slope_reduction | max_slope_reduction. --markdown writes
the tables as Markdown. Notes, warnings and progress go to stderr.

--plots DIR writes the paper's figures into DIR (created if missing), in
each format of --plot-format (default png,svg,pdf): yaw_n<N> (yaw against
time, every round of one N; paper Fig. 3-7), average_slope (average slope
+- standard error against N, log axis; Fig. 8) and max_slope (Fig. 9).
--html FILE writes one self-contained page (tables and inline SVG figures,
nothing fetched) that a browser opens. With --rounds there are no logs, so
only Fig. 8 and 9 are drawn. The yaw figures keep at most 2000 points a run
(min/max per bucket, so spikes show); logs are still streamed, never held.

--predict adds what the noise model predicts for the N present (the same
computation as 'gyro-report predict': bias samples 5 ms apart, as many
readings as the shortest run has, 4000 with --rounds, spaced by the logs'
'# interval_ms:' when every log has the same one, else the paper's 15 ms
with a note): the closed-form mean slope on Fig. 8 in a band of +- the
standard error of an average over the rounds present, and the expected
maximum over the rounds (a seeded Monte Carlo of the same model, by default
with as many runs as that band needs for the rounds present: each edge's
coverage within 0.02, 1 sd; --predict-runs overrides) on Fig. 9 in the band
of its 10-90 % quantiles; also a table after the
summary, "prediction" in the JSON and the HTML, each saying which reading
interval was used. The noise terms are the datasheet's, or --rig-model's,
or --allan-json FILE's (the output of 'gyro-report allan --json').

Moving calibrations: when the logs carry '# stillness_sd_dps:' (gyro-capture
with our firmware), a run whose calibration stillness sd is at least 3 x the
median of the other runs of its N (N >= 10) is flagged as a probable moving
calibration in the tables, the Markdown, the JSON ("moving_calibration",
"stillness") and the HTML, and warned about on stderr; it is never dropped.

Examples:
  gyro-report examples/campaign
  gyro-report runs/ --json report.json --markdown report.md
  gyro-report examples/campaign --plots out/figures --html out/report.html
  gyro-report --rounds regression_rounds.csv      # the paper's own rounds

Subcommands (each has its own --help):
  gyro-report allan FILE...   Allan deviation + IEEE 952 noise terms of a still recording
  gyro-report recommend       the N and sample interval to use for a wait or a target slope
  gyro-report predict         predicted mean/max slope for the paper's N beside its measurements

Exit status: 0 success, 1 bad input (message on stderr), 2 usage error.)";

/// Where the reading interval of `p` came from, in a few words.
std::string reading_interval_text(const gyro::report::ReportPrediction& p) {
  return p.reading_interval_from_logs ? "the logs' interval_ms"
                                      : "the paper's interval; " + p.reading_interval_note;
}

/// The prediction beside the measured summary, for stdout.
std::string prediction_text(const gyro::Campaign& c, const gyro::report::ReportPrediction& p, int d) {
  std::string t =
      fmt::format("\nPrediction ({}: {}), slopes in deg/s\n", p.model, gyro::escape_control(p.source));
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
      gyro::escape_control(reading_interval_text(p)));  // the note quotes the logs' interval_ms
  t += "max_band edges' Monte Carlo standard errors (deg/s):";
  for (const auto& r : p.rows) {
    if (r.max_band_low_se_dps && r.max_band_high_se_dps)
      t += fmt::format(" N={} {:.2g}/{:.2g}", r.samples, *r.max_band_low_se_dps, *r.max_band_high_se_dps);
  }
  t += "\n";
  return t;
}

/// `json` (format_json's object) with a top-level "prediction" key added last.
std::string with_prediction_json(std::string json, const gyro::report::ReportPrediction& p) {
  const std::size_t end = json.rfind('}');
  if (end == std::string::npos) return json;
  std::size_t last = end;
  while (last > 0 && (json[last - 1] == '\n' || json[last - 1] == ' ')) --last;
  return json.substr(0, last) + ",\n  \"prediction\": " + gyro::report::prediction_json(p) + "\n}\n";
}

int run(int argc, char** argv) {
  CLI::App app{kDescription, "gyro-report"};
  app.get_formatter()->column_width(30);

  std::vector<std::string> paths;
  std::string json_path, csv_path, markdown_path, rounds_path;
  std::string plots_dir, plot_formats = "png,svg,pdf", html_path;
  double target_deg = 0.0;
  bool include_partial = false;
  bool quiet = false;
  int decimals = 4;
  bool predict = false, rig_model = false;
  std::string allan_json;
  std::optional<int> predict_runs;  // unset: as many as the band of the maximum needs
  std::uint64_t seed = 1;

  app.add_option("PATH", paths, "run logs, or directories searched recursively for *.csv");
  app.add_option("--json", json_path, "write the JSON report (docs/formats.md) to FILE, '-' for stdout")
      ->type_name("FILE|-");
  app.add_option("--csv", csv_path, "write the tables as one CSV table to FILE, '-' for stdout")
      ->type_name("FILE|-");
  app.add_option("--markdown", markdown_path, "write the tables as Markdown to FILE, '-' for stdout")
      ->type_name("FILE|-");
  auto* plots_opt =
      app.add_option("--plots", plots_dir, "write the paper's figures (Fig. 3-9) into DIR")->type_name("DIR");
  app.add_option("--plot-format", plot_formats, "figure formats for --plots, comma-separated: png, svg, pdf")
      ->type_name("LIST")
      ->default_val("png,svg,pdf")
      ->needs(plots_opt);
  app.add_option("--html", html_path,
                 "write a self-contained HTML report (tables + inline SVG figures) to FILE")
      ->type_name("FILE");
  app.add_option("--rounds", rounds_path,
                 "aggregate per-round coefficients from FILE.csv (columns samples,round,intercept_deg,"
                 "slope_deg_per_s,r2) instead of fitting logs")
      ->type_name("FILE.csv");
  app.add_option("--target-deg", target_deg,
                 "the angle the sensor should report, deg (drift error = |yaw - target|)")
      ->default_val(0.0);
  app.add_option("--decimals", decimals, "decimals in the text and Markdown tables")
      ->default_val(4)
      ->check(CLI::Range(0, 17));
  app.add_flag("--include-partial", include_partial, "also read *.partial logs (runs cut short)");
  auto* predict_opt = app.add_flag("--predict", predict,
                                   "overlay the noise model's predicted mean/max slope (Fig. 8, 9, tables)");
  app.add_option("--allan-json", allan_json, "--predict: noise terms from 'gyro-report allan --json' FILE")
      ->type_name("FILE")
      ->needs(predict_opt);
  app.add_flag("--rig-model", rig_model, "--predict: the virtual rig's sensor model instead of the datasheet")
      ->needs(predict_opt);
  app.add_option("--predict-runs", predict_runs,
                 "--predict: Monte Carlo runs per N (default: enough for the 10-90 % band of the maximum "
                 "over the rounds, 1079 for 5 rounds, 4279 for 20)")
      ->check(CLI::Range(1, 1000000))
      ->needs(predict_opt);
  app.add_option("--seed", seed, "--predict: Monte Carlo seed (run r uses seed + r)")
      ->default_val(1)
      ->needs(predict_opt);
  app.add_flag("-q,--quiet", quiet, "no notes or progress on stderr (errors are still printed)");

  if (const int rc = gyro::report::parse_command_line(app, argc, argv); rc >= 0) return rc;

  auto usage = [](const std::string& message) {
    fmt::print(stderr, "gyro-report: {}\nRun with --help for more information.\n", message);
    return gyro::exit_code::usage;
  };
  if (rounds_path.empty() && paths.empty()) return usage("give at least one PATH (or --rounds FILE.csv)");
  if (!rounds_path.empty() && !paths.empty()) return usage("--rounds takes no PATH arguments");
  if (!rounds_path.empty() && (include_partial || target_deg != 0.0)) {
    return usage("--include-partial and --target-deg apply to logs, not to --rounds");
  }
  if (!std::isfinite(target_deg)) return usage("--target-deg must be a finite angle in degrees");
  int to_stdout = 0;
  for (const std::string* p : {&json_path, &csv_path, &markdown_path}) to_stdout += *p == "-" ? 1 : 0;
  if (to_stdout > 1) return usage("only one of --json, --csv, --markdown can write to stdout ('-')");
  auto formats = gyro::report::parse_plot_formats(plot_formats);
  if (!formats) return usage(formats.error().message);
  if (html_path == "-") return usage("--html needs a FILE (not '-')");
  const bool figures_wanted = !plots_dir.empty() || !html_path.empty();

  gyro::report::Diagnostics diag;
  diag.note = [quiet](const std::string& line) {
    if (!quiet) fmt::print(stderr, "gyro-report: {}\n", gyro::escape_control(line));  // notes echo file names
  };
  diag.progress = !quiet && isatty(STDERR_FILENO) == 1;

  auto fail = [](const gyro::Error& e) {
    fmt::print(stderr, "gyro-report: error: {}\n", gyro::escape_control(e.message));
    return gyro::exit_code::failed;
  };

  std::vector<gyro::RunFit> runs;
  std::vector<gyro::report::RunTrace> traces;        // decimated yaw, for Fig. 3-7
  std::vector<gyro::report::RunInterval> intervals;  // each log's interval_ms, for --predict
  std::vector<gyro::report::RunStillness> stillness;  // each log's calibration stillness
  if (!rounds_path.empty()) {
    auto r = gyro::report::read_rounds(rounds_path);
    if (!r) return fail(r.error());
    runs = std::move(*r);
  } else {
    auto logs = gyro::report::collect_logs(paths, include_partial, diag);
    if (!logs) return fail(logs.error());
    if (logs->size() < 20) diag.progress = false;  // a few small logs: no progress needed
    if (!diag.progress && !quiet && isatty(STDERR_FILENO) == 1) {
      // still show progress for a few large logs (> 64 MB in total)
      std::uintmax_t total = 0;
      for (const auto& p : *logs) {
        std::error_code ec;
        const auto size = std::filesystem::file_size(p, ec);
        if (!ec) total += size;
      }
      diag.progress = total > (64u << 20);
    }
    auto r = gyro::report::fit_logs(*logs, target_deg, diag, figures_wanted ? &traces : nullptr,
                                    predict ? &intervals : nullptr, &stillness);
    if (!r) return fail(r.error());
    runs = std::move(*r);
  }

  auto campaign = gyro::build_campaign(std::move(runs));
  if (!campaign) return fail(campaign.error());

  gyro::report::OutputOptions opt;
  opt.decimals = decimals;
  opt.with_sources = rounds_path.empty();
  const gyro::report::StillnessReview stillness_review = gyro::report::review_stillness(stillness);
  opt.stillness = &stillness_review;
  for (const gyro::report::StillnessVerdict* v : stillness_review.flagged()) {
    diag.note("warning: " + gyro::report::stillness_sentence(*v));
  }

  std::optional<gyro::report::ReportPrediction> prediction;
  if (predict) {
    gyro::report::ReportPredictionOptions po;
    po.allan_json = allan_json;
    po.rig_model = rig_model;
    po.mc_runs = predict_runs;
    po.seed = seed;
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
    const gyro::report::ReadingIntervalChoice interval = gyro::report::choose_reading_interval(intervals);
    po.reading_interval_s = interval.interval_s;
    po.reading_interval_from_logs = interval.from_logs;
    po.reading_interval_note = interval.note;
    if (!interval.from_logs && rounds_path.empty()) diag.note("note: --predict: " + interval.note);
    auto p = gyro::report::predict_for_report(po, ns);
    if (!p) return fail(p.error());
    prediction = std::move(*p);
  }

  // Files first, stdout last: a failed write leaves no half report on stdout.
  std::string stdout_text = to_stdout == 0 ? gyro::report::format_text(*campaign, opt) : std::string();
  if (prediction && to_stdout == 0) stdout_text += prediction_text(*campaign, *prediction, decimals);
  const std::pair<const std::string*,
                  std::string (*)(const gyro::Campaign&, const gyro::report::OutputOptions&)>
      outputs[] = {{&json_path, &gyro::report::format_json},
                   {&csv_path, &gyro::report::format_csv},
                   {&markdown_path, &gyro::report::format_markdown}};
  for (const auto& [path, format] : outputs) {
    if (path->empty()) continue;
    std::string text = format(*campaign, opt);
    if (prediction && path == &json_path) text = with_prediction_json(std::move(text), *prediction);
    if (*path == "-") {
      stdout_text = std::move(text);
    } else if (auto w = gyro::report::write_output(*path, text); !w) {
      return fail(w.error());
    }
  }
  if (figures_wanted) {
    std::vector<std::string> notes;
    if (!rounds_path.empty()) {
      notes.emplace_back(
          "--rounds gives per-round coefficients only: Fig. 3-7 (yaw against time) need the run logs and are "
          "not "
          "drawn; Fig. 8 and 9 are.");
      diag.note("note: " + notes.back());
    }
    auto figures = gyro::report::campaign_figures(*campaign, traces);
    if (prediction) {
      gyro::report::PredictionOverlay overlay;
      overlay.model = prediction->model;
      overlay.rounds = prediction->rounds;
      overlay.max_low_probability = prediction->max_band_low_probability;
      overlay.max_high_probability = prediction->max_band_high_probability;
      constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
      for (const auto& r : prediction->rows) {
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
      gyro::report::overlay_prediction(figures, overlay);
    }
    if (!plots_dir.empty()) {
      auto written = gyro::report::write_figures(plots_dir, figures, *formats);
      if (!written) return fail(written.error());
      diag.note(fmt::format("wrote {} figure files into {}", written->size(), plots_dir));
    }
    if (!html_path.empty()) {
      std::vector<gyro::report::HtmlFigure> inline_figures;
      for (const auto& fig : figures) {
        auto svg = gyro::report::render(fig.plot, gyro::report::PlotFormat::svg);
        if (!svg) return fail(svg.error());
        inline_figures.push_back({fig.stem, fig.caption, gyro::report::inline_svg(*svg, fig.stem + "-")});
      }
      const std::string page = gyro::report::format_html(*campaign, opt, inline_figures, notes,
                                                         prediction ? &*prediction : nullptr);
      if (auto w = gyro::report::write_output(html_path, page); !w) return fail(w.error());
      diag.note(fmt::format("wrote the HTML report {}", html_path));
    }
  }
  if (auto w = gyro::report::write_output("-", stdout_text); !w) return fail(w.error());
  return gyro::exit_code::ok;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc > 1 && std::string_view(argv[1]) == "allan") return gyro::report::run_allan(argc - 1, argv + 1);
    if (argc > 1 && std::string_view(argv[1]) == "recommend")
      return gyro::report::run_recommend(argc - 1, argv + 1);
    if (argc > 1 && std::string_view(argv[1]) == "predict")
      return gyro::report::run_predict(argc - 1, argv + 1);
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gyro-report: error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "gyro-report: error: unexpected failure\n");
  }
  return gyro::exit_code::failed;
}
