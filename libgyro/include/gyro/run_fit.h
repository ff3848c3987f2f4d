// gyro/run_fit.h: one run log -> its drift fit (the arrow runs -> fits).
//
// Streams a run log (gyro/log.h) and fits a straight line to its drift error
// |yaw_deg - target| against t_s (gyro/drift.h, gyro/fit.h), in O(1) memory
// whatever the log's size. gyro-report and the benchmarks both call it, so
// what bench/ times is what users run. A caller that also wants the rows (a
// figure's trace, a progress bar) gets each batch as it is read.
//
//   auto fit = gyro::fit_run_log("runs/n10_r1.csv");
//   if (!fit) return fail(fit.error());
//   use(fit->info.samples, fit->info.round, fit->line.slope);
#pragma once

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "gyro/fit.h"
#include "gyro/log.h"
#include "gyro/result.h"

namespace gyro {

/// How fit_run_log reads and what it tells the caller on the way.
struct RunFitOptions {
  double target_deg = 0.0;  ///< the yaw the sensor should read (still: 0)
  LogReadOptions read;      ///< the reader's block and batch sizes
  /// Called with every batch of rows, in order, after they were fitted
  /// (empty: not called).
  std::function<void(std::span<const LogRow> rows, std::uint64_t rows_so_far)> on_batch;
};

/// A run log's fit.
struct RunLogFit {
  LogInfo info;                       ///< the log's metadata and columns
  LinearFit line;                     ///< drift error against t_s
  std::vector<std::string> warnings;  ///< the reader's (file:line each)
};

/// Reads the log at `path` and fits its drift error. Fails as LogReader
/// does (io_error, parse_error and missing_metadata naming file:line), or
/// with the fit's code (too_few_points: fewer than 2 rows) and a message
/// "PATH: cannot fit the drift error: ...".
Result<RunLogFit> fit_run_log(const std::filesystem::path& path, const RunFitOptions& options = {});

}  // namespace gyro
