// port_lock.h: the UUCP lock file that says which process owns a serial port.
//
// LCK..<name> in the lock directory holds the owner's pid as ten ASCII
// digits and a newline, the format minicom, cu, picocom and the UUCP tools
// read and write. gyro-capture also holds the file with flock() for as long
// as it owns the port, so its lock dies with it. A lock is respected when
// either holds: the flock is held, or the pid in the file is alive (a tool
// that writes the pid only). See docs/capture.md "One port, one process".
//
//   auto lock = PortLockFile::acquire("/run/lock/LCK..ttyUSB0");
//   if (!lock) { print(lock.error().message); return 1; }  // names the holder
//   for (const auto& n : lock->notes()) print(n);            // e.g. a stale lock taken over
#pragma once

#include <string>
#include <vector>

#include "gyro/result.h"

namespace gyro::capture {

/// A held port lock. Move-only; destruction releases it and removes the
/// file, but only while the path still names the file this object locked.
class PortLockFile {
 public:
  /// Takes the lock at `path`. Never modifies or removes a lock that is not
  /// taken: a refusal leaves the file exactly as it was. Refuses (io_error,
  /// the message naming the holder's pid and program and the file) when:
  /// another process holds the flock; or the file names a live pid other
  /// than ours. Refuses (io_error) a path that is a symlink, not a regular
  /// file, or a file with more than one link, so a link planted in a
  /// world-writable lock directory never makes us truncate another file.
  /// Takes over, with a note saying so, a lock whose pid is dead or whose
  /// content is not a pid, when no flock is held. io_error when the file
  /// cannot be created or written.
  static Result<PortLockFile> acquire(const std::string& path);

  PortLockFile(PortLockFile&& other) noexcept;
  PortLockFile& operator=(PortLockFile&& other) noexcept;
  PortLockFile(const PortLockFile&) = delete;
  PortLockFile& operator=(const PortLockFile&) = delete;
  ~PortLockFile();

  /// The lock file's path.
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  /// One line each for what the caller should tell the user (a stale lock
  /// taken over, and whose it was).
  [[nodiscard]] const std::vector<std::string>& notes() const noexcept { return notes_; }

 private:
  PortLockFile() = default;
  void release() noexcept;
  int fd_ = -1;
  std::string path_;
  std::vector<std::string> notes_;
};

/// The name of process `pid` (/proc/PID/comm) with control characters
/// escaped, or "" when it cannot be read.
std::string process_name(long pid);

}  // namespace gyro::capture
