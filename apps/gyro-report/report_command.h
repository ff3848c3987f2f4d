// gyro-report's main command (no subcommand): from the command line's
// request to the written outputs. It reads the run logs (or --rounds), fits
// and aggregates them, adds --predict's prediction, writes --json, --csv,
// --markdown, --plots and --html, and hands back the text for stdout;
// main.cpp only parses the command line into a ReportRequest and prints.
//
//   gyro::report::ReportRequest r;
//   r.paths = {"examples/campaign"};
//   r.json_path = "report.json";
//   if (auto problem = gyro::report::usage_problem(r)) return usage(*problem);
//   auto text = gyro::report::run_report(r, diag);  // report.json written
//   if (text) std::fputs(text->c_str(), stdout);
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gyro/campaign.h"
#include "gyro/result.h"
#include "paper_figures.h"
#include "recommend_command.h"
#include "report.h"

namespace gyro::report {

/// What the command line asks for (the options of `gyro-report --help`).
struct ReportRequest {
  std::vector<std::string> paths;            ///< run logs or directories (empty with rounds_path)
  std::string rounds_path;                   ///< --rounds FILE.csv (empty: fit the logs)
  std::string json_path;                     ///< --json FILE|- (empty: none)
  std::string csv_path;                      ///< --csv FILE|-
  std::string markdown_path;                 ///< --markdown FILE|-
  std::string plots_dir;                     ///< --plots DIR (empty: no figure files)
  std::string plot_formats = "png,svg,pdf";  ///< --plot-format LIST
  std::string html_path;                     ///< --html FILE (empty: no page)
  double target_deg = 0.0;                   ///< --target-deg
  bool include_partial = false;              ///< --include-partial
  int decimals = 4;                          ///< --decimals (CLI11 checks 0..17)
  bool predict = false;                      ///< --predict
  bool rig_model = false;                    ///< --rig-model
  std::string allan_json;                    ///< --allan-json FILE (empty: not used)
  std::optional<int> predict_runs;           ///< --predict-runs (unset: as many as the band needs)
  std::uint64_t seed = 1;                    ///< --seed
};

/// The first reason `r` cannot run, as the sentence printed after
/// "gyro-report: " (exit code usage), checked in this order: no PATH and no
/// --rounds, both, --include-partial / --target-deg with --rounds, a
/// non-finite --target-deg, more than one output to '-', a bad
/// --plot-format list, --html '-'. nullopt when `r` can run.
std::optional<std::string> usage_problem(const ReportRequest& r);

/// Runs a request that passed usage_problem(): reads the inputs, writes
/// every file output (files before stdout, so a failed write leaves no half
/// report on stdout) and returns what goes to stdout: the text tables (with
/// --predict's table), or the one output given as '-'. Notes and warnings go
/// to diag.note; progress is shown only when diag.progress and the logs are
/// many (>= 20) or large (> 64 MiB in total). Errors: the inputs' (naming
/// file:line), the prediction's, a file that cannot be written.
Result<std::string> run_report(const ReportRequest& r, Diagnostics diag);

/// The prediction beside the measured summary, for the text report: a table
/// of measured and predicted slopes per N of `c` (`decimals` decimals) and
/// the sentences saying how they were computed. Text from the logs (the
/// source, the reading-interval note) is shown escaped.
std::string prediction_text(const Campaign& c, const ReportPrediction& p, int decimals);

/// The report's JSON text: campaign_json() of `c` with a top-level
/// "prediction" key (prediction_json() of `p`) added last when `p` is given.
std::string report_json(const Campaign& c, const OutputOptions& opt, const ReportPrediction* p);

/// The prediction as the overlay of Fig. 8 and 9: one entry per row of `p`
/// (a missing band edge becomes NaN in the mean band; the maximum's line and
/// band only for the rows that have them).
PredictionOverlay prediction_overlay(const ReportPrediction& p);

}  // namespace gyro::report
