// run_files.h: the campaign's log files on disk.
//
// One log per run, named n<N>_r<round>.csv in the output directory, in the
// contract of docs/formats.md (written by gyro::LogWriter). A run is
// written as NAME.partial (created exclusively: never through a symlink,
// never over a file) and published as NAME only when it has all its
// readings, after an fsync, with a rename that never replaces a file
// (file_publish.h): a log that exists is never overwritten, even by a race
// with another process. A run cut short (stop, failure, signal, power loss)
// keeps its .partial with every reading received: each row is pushed to the
// OS as it comes (SIGKILL loses nothing written) and fsynced every
// kSyncRows rows or kSyncAge (a power cut loses fewer than kSyncRows rows,
// all written within kSyncAge of the last fsync). The directory is fsynced
// after every create and rename.
//
// --resume: the runs whose final log exists are done; the campaign restarts
// at the first missing one. A .partial left by an earlier attempt is never
// overwritten: it is moved aside to NAME.partial.K (the first free K >= 1).
// Without --resume an existing final log of the campaign is an error (a
// campaign never silently replaces data).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "file_publish.h"
#include "gyro/log.h"
#include "gyro/result.h"
#include "session.h"

namespace gyro::capture {

/// The final file name of a run's log ("n10_r1.csv").
std::string run_file_name(int samples, int round);

/// Creates `dir` if missing: io_error when it cannot be created or is not a
/// writable directory.
Result<void> prepare_out_dir(const std::filesystem::path& dir);

/// Prepares `dir` (prepare_out_dir) for the runs `runs`: fails with
/// io_error when it cannot be created or is not a writable directory; with
/// invalid_argument naming the file when, without `resume`, a final log of
/// one of the runs exists already. With `resume` it returns the runs whose
/// final log is missing (in order), otherwise `runs` unchanged.
Result<std::vector<std::pair<int, int>>> plan_runs(const std::filesystem::path& dir,
                                                   const std::vector<std::pair<int, int>>& runs, bool resume);

/// Writes the runs' logs: a SessionHost's begin/write/end, on disk.
class RunFiles {
 public:
  /// A growing log is fsynced after this many rows ...
  static constexpr std::uint64_t kSyncRows = 64;
  /// ... or at the first row this long after the last fsync.
  static constexpr std::chrono::seconds kSyncAge{1};

  /// Logs go to `dir`; `metadata` (port, baud, ...) is added to every log
  /// after the session's keys, and `started_at` (ISO 8601 UTC, at the run's
  /// start) last.
  RunFiles(std::filesystem::path dir, std::vector<std::pair<std::string, std::string>> metadata);

  /// Opens NAME.partial for `run` (moving an older .partial aside to the
  /// first free NAME.partial.K). io_error when the file cannot be created,
  /// or when something other than a regular file is at NAME.partial (a
  /// symlink: refused, left as it is).
  Result<void> begin(const RunStart& run);
  /// Appends one reading (pushed to the OS, fsynced as kSyncRows says).
  /// io_error on a failed write (disk full: the .partial stays, with what
  /// was written).
  Result<void> write(const Reading& reading);
  /// Fsyncs and closes the log; when `completed`, publishes it under its
  /// final name (never replacing a file there). io_error when that fails:
  /// the final name exists (made by another process), a failed fsync or
  /// rename; the .partial stays then.
  Result<void> end(bool completed);
  /// Fills a reserved entry of the open log (RunStart::reserved,
  /// gyro::LogWriter::fill_reserved). invalid_argument when no log is open
  /// or the key was not reserved; io_error as write().
  Result<void> fill(std::string_view key, std::string_view value);

  /// The path being written, if a run is open.
  [[nodiscard]] std::optional<std::filesystem::path> current() const;
  /// Paths of the final logs written so far.
  [[nodiscard]] const std::vector<std::filesystem::path>& finished() const noexcept { return finished_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<std::string, std::string>> metadata_;
  Result<void> move_aside(const std::filesystem::path& partial);

  std::optional<LogWriter> writer_;
  std::optional<SyncPolicy> sync_;
  std::filesystem::path partial_;
  std::filesystem::path final_;
  bool extended_ = false;
  std::vector<std::filesystem::path> finished_;
};

/// The current UTC time as ISO 8601 with seconds ("2026-12-13T03:04:05Z").
std::string utc_now_iso8601();

}  // namespace gyro::capture
