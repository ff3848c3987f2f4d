// gyro-report's internals: reading the inputs (logs or a rounds CSV) into
// runs, and writing the campaign as text tables, JSON, CSV and Markdown.
// Only main.cpp touches the command line and the process's streams.
#pragma once

#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gyro/campaign.h"
#include "gyro/decimate.h"
#include "gyro/result.h"
#include "stillness.h"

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

/// What one run log says about the spacing of its readings (for --predict).
struct RunInterval {
  std::string source;                      ///< the log file
  std::optional<std::string> interval_ms;  ///< its `# interval_ms:` value as written (absent: no such key)
};

/// Fits every log (streamed: rows are never held): drift error
/// |yaw_deg - target_deg| against t_s. Errors name file:line. When `traces`
/// is given, also appends each run's decimated yaw to it (same order); when
/// `intervals` is given, each run's interval_ms metadata; when `stillness`
/// is given, each run's calibration stillness (stillness_sd_dps).
Result<std::vector<RunFit>> fit_logs(const std::vector<std::filesystem::path>& logs, double target_deg,
                                     const Diagnostics& diag, std::vector<RunTrace>* traces = nullptr,
                                     std::vector<RunInterval>* intervals = nullptr,
                                     std::vector<RunStillness>* stillness = nullptr);

/// The paper's reading interval, s (15 ms), used when the logs do not say.
inline constexpr double kPaperReadingIntervalS = 0.015;

/// The reading interval to predict with, and where it came from.
struct ReadingIntervalChoice {
  double interval_s = kPaperReadingIntervalS;  ///< s
  bool from_logs = false;                      ///< the logs' interval_ms (else the paper's 15 ms)
  std::string note;                            ///< why the logs' value was not used (empty when it was)
};

/// The logs' common `interval_ms` when every log has one, all agree (within
/// 1e-9 relative) and it is a whole number of `step_s` (the Monte Carlo's
/// integration step; > 0) in (0, 10 s]; otherwise the paper's 15 ms with a
/// note naming the first log that is missing it, the values that disagree,
/// or the value that cannot be used. No logs (--rounds): the paper's 15 ms
/// with a note.
ReadingIntervalChoice choose_reading_interval(const std::vector<RunInterval>& runs, double step_s = 0.001);

/// Reads per-round coefficients from a CSV with the columns samples, round,
/// intercept_deg, slope_deg_per_s, r2 (any order, more columns ignored):
/// libgyro's gyro::read_rounds (gyro/rounds_reader.h). Errors name file:line.
Result<std::vector<RunFit>> read_rounds(const std::filesystem::path& path);

/// How to print.
struct OutputOptions {
  int decimals = 4;           ///< decimals in text and Markdown tables
  bool with_sources = true;   ///< false for --rounds: no points, no sources
  /// Moving-calibration flags (stillness.h); null, or no stillness in any
  /// log: the outputs have no stillness column.
  const StillnessReview* stillness = nullptr;
};

/// The text report (tables like the paper's, a summary, the reductions).
std::string format_text(const Campaign& c, const OutputOptions& opt);
/// The JSON contract of docs/formats.md as a document (doubles kept whole).
nlohmann::ordered_json campaign_json(const Campaign& c, const OutputOptions& opt);
/// campaign_json() printed (json_output.h): full double precision.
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
