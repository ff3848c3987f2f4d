// gyro-report's internals: reading the inputs (logs or a rounds CSV) into
// runs, and writing the campaign as text tables, JSON, CSV and Markdown.
// Only main.cpp touches the command line and the process's streams.
#pragma once

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "gyro/campaign.h"
#include "gyro/decimate.h"
#include "gyro/result.h"

namespace gyro::report {

/// Where notes, warnings and progress go (stderr in the program).
struct Diagnostics {
  std::function<void(const std::string&)> note;  ///< one line, no '\n'
  bool progress = false;                         ///< show progress (stderr is a terminal)
};

/// The log files under `paths`: files as given, directories searched
/// recursively for `*.csv` (and `*.partial` files, a run cut short, which are
/// skipped with a note unless `include_partial`). Sorted, so the reading order
/// does not depend on the file system. io_error for a path that does not
/// exist; not_found when no log is found at all.
Result<std::vector<std::filesystem::path>> collect_logs(const std::vector<std::string>& paths, bool include_partial,
                                                        const Diagnostics& diag);

/// One run's yaw against time for Fig. 3-7, decimated while streaming
/// (gyro/decimate.h): at most kTracePoints points, spikes kept.
struct RunTrace {
  int samples = 0;                 ///< N
  int round = 0;                   ///< round number
  std::string source;              ///< the log file
  std::vector<XYPoint> points;     ///< (t_s, yaw_deg), in file order
};

/// Points kept per run for the yaw figures.
inline constexpr std::size_t kTracePoints = 2000;

/// Fits every log (streamed: rows are never held): drift error
/// |yaw_deg - target_deg| against t_s. Errors name file:line. When `traces`
/// is given, also appends each run's decimated yaw to it (same order).
Result<std::vector<RunFit>> fit_logs(const std::vector<std::filesystem::path>& logs, double target_deg,
                                     const Diagnostics& diag, std::vector<RunTrace>* traces = nullptr);

/// Reads per-round coefficients from a CSV with the columns samples, round,
/// intercept_deg, slope_deg_per_s, r2 (any order, more columns ignored).
/// Errors name file:line.
Result<std::vector<RunFit>> read_rounds(const std::filesystem::path& path);

/// How to print.
struct OutputOptions {
  int decimals = 4;           ///< decimals in text and Markdown tables
  bool with_sources = true;   ///< false for --rounds: no points, no sources
};

/// The text report (tables like the paper's, a summary, the reductions).
std::string format_text(const Campaign& c, const OutputOptions& opt);
/// The JSON contract of docs/formats.md, full double precision.
std::string format_json(const Campaign& c, const OutputOptions& opt);
/// One tidy CSV table of the same numbers, full double precision. Columns
/// samples,statistic,round,intercept_deg,slope_deg_per_s,r2,points,source,
/// to_samples,percent; `statistic` is `run` (one a round: round, the three
/// coefficients, points and source), `average`, `standard_error` (empty
/// cells with one run), `max_slope` (slope column), and after the conditions
/// `average_slope_reduction` / `max_slope_reduction` (samples = the smallest
/// N, to_samples = the largest, percent). points/source are empty with
/// --rounds.
std::string format_csv(const Campaign& c, const OutputOptions& opt);
/// The same tables in Markdown.
std::string format_markdown(const Campaign& c, const OutputOptions& opt);

/// The note on rounding: when the average-slope reduction computed from the
/// averages rounded to `decimals` differs (at 2 decimals) from the exact
/// one, a sentence saying both (the paper prints the rounded one); else empty.
std::string rounding_note(const Campaign& c, int decimals);

/// Writes `text` to `path` ("-" = stdout). io_error naming the path.
Result<void> write_output(const std::string& path, const std::string& text);

}  // namespace gyro::report
