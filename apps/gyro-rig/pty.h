// pty.h: the rig's end of a pseudo-terminal, optionally behind a symlink.
//
// The rig holds the master side and keeps one descriptor of the slave side
// open itself, so the pty survives a client closing and reopening it (on
// Linux the master sees EIO/HUP whenever no slave descriptor is open). The
// slave is put in raw mode (no echo, no line discipline) at 115200 baud, as
// a USB serial adapter would be. `link` (optional) is replaced by a symlink
// to the slave's path; close() removes it again if it still points there.
#pragma once

#include <string>

#include "gyro/result.h"

namespace gyro::rig {

/// One pseudo-terminal. Move-only; the destructor closes it.
class Pty {
 public:
  /// Opens a pty, raw, non-blocking master; links `link` to it when not
  /// empty. io_error (with the reason) when the pty cannot be made or the
  /// link cannot be placed (e.g. `link` exists and is not a symlink).
  static Result<Pty> open(const std::string& link);

  Pty() = default;
  Pty(Pty&& other) noexcept;
  Pty& operator=(Pty&& other) noexcept;
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  ~Pty();

  /// True while open.
  [[nodiscard]] bool is_open() const noexcept { return master_ >= 0; }
  /// The master descriptor (non-blocking), -1 when closed.
  [[nodiscard]] int master_fd() const noexcept { return master_; }
  /// The slave's path ("/dev/pts/5").
  [[nodiscard]] const std::string& slave_path() const noexcept { return slave_path_; }
  /// The symlink (empty when none).
  [[nodiscard]] const std::string& link() const noexcept { return link_; }

  /// Closes both descriptors and removes the link (if it still points to
  /// this pty). Idempotent.
  void close() noexcept;

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
  std::string link_;
};

}  // namespace gyro::rig
