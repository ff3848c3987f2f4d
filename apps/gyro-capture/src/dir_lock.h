// dir_lock.h: one campaign per output directory.
//
// Two campaigns writing one --out directory (on two ports, or a replay
// beside a live capture) would refuse or move aside each other's logs and
// mix two campaigns in one set. A lock file in the directory,
// DIR/.gyro-capture.lock, holding "PID PROGRAM\n" and held with flock() for
// the campaign's life, refuses the second whatever port it uses:
//
//   auto lock = DirLock::acquire("runs", "gyro-capture");
//   if (!lock) return fail(lock.error().message);
//   // "runs: in use by gyro-capture (pid 1234; lock file runs/.gyro-capture.lock): ..."
//
// A lock file whose holder is gone holds no flock (the kernel drops it with
// the process, even after SIGKILL): it is stale and taken over. A refused
// instance never writes, truncates or removes the holder's file. The holder
// removes it when it lets go, while still holding the flock; a newcomer
// checks after its flock that the name still leads to the file it locked,
// so two instances never both hold the lock.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "gyro/result.h"

namespace gyro::capture {

class DirLock {
 public:
  /// The lock file's name in the directory.
  static constexpr std::string_view kFileName = ".gyro-capture.lock";

  /// Takes the lock of the existing directory `dir` for this process,
  /// naming `program` in it. io_error when another process holds it (the
  /// message names its pid and program and the lock file), when the lock
  /// file is not a regular file with one link (a symlink or hard link
  /// planted there is never followed), or when it cannot be created.
  static Result<DirLock> acquire(const std::filesystem::path& dir, std::string_view program);

  DirLock(DirLock&& other) noexcept;
  DirLock& operator=(DirLock&& other) noexcept;
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  /// Removes the lock file and lets go of the lock.
  ~DirLock();

  /// The lock file.
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  /// What a stale lock file taken over said ("1234 gyro-capture"); empty
  /// when the file was new or empty.
  [[nodiscard]] const std::string& taken_over() const noexcept { return taken_over_; }

 private:
  DirLock() = default;
  void release() noexcept;
  std::filesystem::path path_;
  int fd_ = -1;
  std::string taken_over_;
};

}  // namespace gyro::capture
