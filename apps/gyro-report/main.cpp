// gyro-report: the paper's Tables 3-7 from run logs.
//
// Only the wiring: the command line parsed into a ReportRequest (or handed
// to a subcommand), gyro_report_core run on it (report_command.h), its text
// printed. Exit codes: gyro_apps/exit_code.h (ok, failed: bad input, usage).
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "allan_command.h"
#include "cli_subcommand.h"
#include "gyro/text_escape.h"
#include "gyro_apps/command_line.h"
#include "gyro_apps/exit_code.h"
#include "recommend_command.h"
#include "replay_protocol_command.h"
#include "report_command.h"
#include "temp_command.h"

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

The subcommands below each have their own --help (gyro-report allan --help).

Exit status: 0 success, 1 bad input (message on stderr), 2 usage error.)";

int run(int argc, char** argv) {
  CLI::App app{kDescription, "gyro-report"};
  auto formatter = std::make_shared<gyro::report::SubcommandListing>();
  formatter->column_width(30);
  app.formatter(formatter);
  const gyro::apps::Subcommand allan = gyro::report::add_allan_command(app);
  const gyro::apps::Subcommand recommend = gyro::report::add_recommend_command(app);
  const gyro::apps::Subcommand predict = gyro::report::add_predict_command(app);
  const gyro::apps::Subcommand replay = gyro::report::add_replay_protocol_command(app);
  const gyro::apps::Subcommand temp = gyro::report::add_temp_command(app);
  app.require_subcommand(0, 1);

  gyro::report::ReportRequest req;
  bool quiet = false;

  app.add_option("PATH", req.paths, "run logs, or directories searched recursively for *.csv");
  app.add_option("--json", req.json_path, "write the JSON report (docs/formats.md) to FILE, '-' for stdout")
      ->type_name("FILE|-");
  app.add_option("--csv", req.csv_path, "write the tables as one CSV table to FILE, '-' for stdout")
      ->type_name("FILE|-");
  app.add_option("--markdown", req.markdown_path, "write the tables as Markdown to FILE, '-' for stdout")
      ->type_name("FILE|-");
  auto* plots_opt = app.add_option("--plots", req.plots_dir, "write the paper's figures (Fig. 3-9) into DIR")
                        ->type_name("DIR");
  app.add_option("--plot-format", req.plot_formats,
                 "figure formats for --plots, comma-separated: png, svg, pdf")
      ->type_name("LIST")
      ->default_val("png,svg,pdf")
      ->needs(plots_opt);
  app.add_option("--html", req.html_path,
                 "write a self-contained HTML report (tables + inline SVG figures) to FILE")
      ->type_name("FILE");
  app.add_option("--rounds", req.rounds_path,
                 "aggregate per-round coefficients from FILE.csv (columns samples,round,intercept_deg,"
                 "slope_deg_per_s,r2) instead of fitting logs")
      ->type_name("FILE.csv");
  app.add_option("--target-deg", req.target_deg,
                 "the angle the sensor should report, deg (drift error = |yaw - target|)")
      ->default_val(0.0);
  app.add_option("--decimals", req.decimals, "decimals in the text and Markdown tables")
      ->default_val(4)
      ->check(CLI::Range(0, 17));
  app.add_flag("--include-partial", req.include_partial, "also read *.partial logs (runs cut short)");
  auto* predict_opt = app.add_flag("--predict", req.predict,
                                   "overlay the noise model's predicted mean/max slope (Fig. 8, 9, tables)");
  app.add_option("--allan-json", req.allan_json,
                 "--predict: noise terms from 'gyro-report allan --json' FILE")
      ->type_name("FILE")
      ->needs(predict_opt);
  app.add_flag("--rig-model", req.rig_model,
               "--predict: the virtual rig's sensor model instead of the datasheet")
      ->needs(predict_opt);
  app.add_option("--predict-runs", req.predict_runs,
                 "--predict: Monte Carlo runs per N (default: enough for the 10-90 % band of the maximum "
                 "over the rounds, 1079 for 5 rounds, 4279 for 20)")
      ->check(CLI::Range(1, 1000000))
      ->needs(predict_opt);
  app.add_option("--seed", req.seed, "--predict: Monte Carlo seed (run r uses seed + r)")
      ->default_val(1)
      ->needs(predict_opt);
  app.add_flag("-q,--quiet", quiet, "no notes or progress on stderr (errors are still printed)");

  if (const int rc = gyro::apps::parse_command_line(app, argc, argv); rc >= 0) return rc;
  if (auto rc = gyro::apps::run_chosen(app, {allan, recommend, predict, replay, temp}, "gyro-report"))
    return *rc;

  if (auto problem = gyro::report::usage_problem(req))
    return gyro::apps::usage_error("gyro-report", *problem);

  gyro::report::Diagnostics diag;
  diag.note = [quiet](const std::string& line) {
    if (!quiet) fmt::print(stderr, "gyro-report: {}\n", gyro::escape_control(line));  // notes echo file names
  };
  diag.progress = !quiet && isatty(STDERR_FILENO) == 1;
  auto fail = [](const gyro::Error& e) {
    fmt::print(stderr, "gyro-report: error: {}\n", gyro::escape_control(e.message));
    return gyro::exit_code::failed;
  };
  auto text = gyro::report::run_report(req, std::move(diag));
  if (!text) return fail(text.error());
  if (auto w = gyro::report::write_output("-", *text); !w) return fail(w.error());
  return gyro::exit_code::ok;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gyro-report: error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "gyro-report: error: unexpected failure\n");
  }
  return gyro::exit_code::failed;
}
