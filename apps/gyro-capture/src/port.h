// port.h: opening a serial port for exclusive use.
//
// Only one process at a time owns a port. Two locks, because each alone has
// a hole:
//   1. the UUCP lock file, LCK..<name> in the lock directory (/run/lock by
//      default, the FHS place minicom and the UUCP tools use), with the
//      owner's pid, held with flock() (port_lock.h): a second gyro-capture,
//      or a minicom that wrote its pid there, is refused by name; a lock
//      whose owner is gone is taken over;
//   2. TIOCEXCL on the open tty: any other program's open() then fails with
//      EBUSY (root is exempt from TIOCEXCL: the lock file still stops a
//      second gyro-capture run as root).
// The port is put in raw mode (cfmakeraw: 8N1, no echo, no flow control, no
// line discipline) at the requested baud rate, CLOCAL and CREAD set, VMIN 1 (non-blocking reads: EAGAIN,
// never 0, when no data). A symlink (the virtual rig's --link) is resolved first, so the lock names the real
// device whatever path was given.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gyro/result.h"
#include "port_lock.h"

namespace gyro::capture {

/// An open, locked, raw serial port. Move-only; closing releases both locks.
class LockedPort {
 public:
  /// Opens `path` at `baud` (one of the termios rates: 9600 ... 4000000),
  /// locked as described above, with the lock file in `lock_dir`. Fails
  /// with: not_found (no such port), invalid_argument (unsupported baud, not
  /// a tty), io_error (permission, EBUSY, the lock held or refused: the
  /// message starts with `path` and names the holder and the lock file).
  static Result<LockedPort> open(const std::string& path, int baud, const std::string& lock_dir);

  LockedPort(LockedPort&& other) noexcept;
  LockedPort& operator=(LockedPort&& other) noexcept;
  LockedPort(const LockedPort&) = delete;
  LockedPort& operator=(const LockedPort&) = delete;
  ~LockedPort();

  /// The tty's file descriptor (non-blocking). The LockedPort keeps owning
  /// it unless release_fd() is called.
  [[nodiscard]] int fd() const noexcept { return fd_; }
  /// Hands the descriptor over (e.g. to an Asio serial_port, which closes it
  /// then); the lock file stays held by this object.
  int release_fd() noexcept;
  /// The resolved device path.
  [[nodiscard]] const std::string& device() const noexcept { return device_; }
  /// The lock file's path.
  [[nodiscard]] const std::string& lock_path() const noexcept { return lock_path_; }
  /// What taking the lock had to say (a stale lock taken over), one line
  /// each, for the caller to print.
  [[nodiscard]] std::vector<std::string> notes() const {
    return lock_ ? lock_->notes() : std::vector<std::string>{};
  }

 private:
  LockedPort() = default;
  void close_all() noexcept;
  int fd_ = -1;
  std::optional<PortLockFile> lock_;
  std::string device_;
  std::string lock_path_;
};

/// Switches an open tty (a LockedPort's, or the descriptor it handed over)
/// to `baud` (a termios rate, as for open()), in and out, once what was
/// written has left (TCSADRAIN); the other settings stay. invalid_argument
/// for a rate termios does not know, io_error naming the call that failed.
Result<void> set_port_baud(int fd, int baud);

/// Appends everything a non-blocking descriptor holds now to `out` (reads
/// until EAGAIN, retrying EINTR). Returns nullopt when the port is still
/// fine, else why it failed ("end of file", the errno text); the bytes read
/// before the failure are in `out` either way.
std::optional<std::string> read_available(int fd, std::vector<std::uint8_t>& out);

/// The lock file name for a device path ("/dev/ttyUSB0" -> "LCK..ttyUSB0",
/// "/dev/pts/3" -> "LCK..pts_3").
std::string lock_file_name(const std::string& device);

}  // namespace gyro::capture
