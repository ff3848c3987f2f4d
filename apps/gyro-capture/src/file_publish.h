// file_publish.h: making gyro-capture's files durable, and publishing a
// finished file under its final name without ever replacing another file.
//
// A file is written under a temporary name (NAME.partial, created with
// gyro::CreateMode::exclusive) and published under its final name only when
// complete:
//
//   if (auto ok = publish_no_replace("runs/n10_r1.csv.partial", "runs/n10_r1.csv"); !ok) ...
//
// Publishing never replaces: renameat2(RENAME_NOREPLACE), or link() +
// unlink() where the filesystem lacks that flag; either way a file already
// at the final name stays as it was, even when another process creates it
// at the same moment. The directory is fsynced after, so the new name
// survives a power cut. SyncPolicy says when a growing file is fsynced.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>

#include "gyro/result.h"

namespace gyro::capture {

/// Renames `from` to `to` unless something is at `to`: 0, or the errno
/// (EEXIST when `to` exists; `from` then stays where it was).
int rename_no_replace(const std::filesystem::path& from, const std::filesystem::path& to);

/// rename_no_replace's fallback for filesystems without RENAME_NOREPLACE:
/// link(from, to) (which never replaces) then unlink(from). 0 or the errno.
/// Public for its test.
int rename_by_link(const std::filesystem::path& from, const std::filesystem::path& to);

/// fsync of the directory `dir`, so that the names created or renamed in it
/// survive a power cut. io_error naming it.
Result<void> sync_directory(const std::filesystem::path& dir);

/// Publishes the complete file `from` (already fsynced by the caller) as
/// `to` with rename_no_replace, then fsyncs the directory. io_error when `to`
/// exists ("exists already", `from` kept) or the rename or fsync fails.
Result<void> publish_no_replace(const std::filesystem::path& from, const std::filesystem::path& to);

/// When a growing file is fsynced: after `max_rows` rows (0: no row limit)
/// or at the first row written `max_age` or more after the last fsync,
/// whichever comes first. So the rows not yet on disk are always fewer
/// than `max_rows` and were all written less than `max_age` after the last
/// fsync. The caller fsyncs when row_written() says so, then calls synced().
class SyncPolicy {
 public:
  using Clock = std::chrono::steady_clock;
  /// `now`: when the file was last fsynced (its creation).
  SyncPolicy(std::uint64_t max_rows, Clock::duration max_age, Clock::time_point now) noexcept
      : max_rows_(max_rows), max_age_(max_age), last_(now) {}

  /// A row was written at `now`: true when the file must be fsynced now.
  [[nodiscard]] bool row_written(Clock::time_point now) noexcept {
    ++pending_;
    return (max_rows_ > 0 && pending_ >= max_rows_) || now - last_ >= max_age_;
  }
  /// The file was fsynced at `now`.
  void synced(Clock::time_point now) noexcept {
    pending_ = 0;
    last_ = now;
  }
  /// Rows written since the last fsync.
  [[nodiscard]] std::uint64_t pending() const noexcept { return pending_; }

 private:
  std::uint64_t max_rows_;
  Clock::duration max_age_;
  Clock::time_point last_;
  std::uint64_t pending_ = 0;
};

}  // namespace gyro::capture
