// The output directory's lock (see dir_lock.h).
#include "dir_lock.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <utility>

namespace gyro::capture {
namespace fs = std::filesystem;

namespace {

/// The file's first line, blanks trimmed (at most 255 bytes read).
std::string first_line(int fd) {
  std::array<char, 256> buf{};
  const ssize_t n = ::pread(fd, buf.data(), buf.size() - 1, 0);
  if (n <= 0) return {};
  std::string text(buf.data(), static_cast<std::size_t>(n));
  text = text.substr(0, text.find('\n'));
  // Shown in a message: only printable ASCII passes.
  for (char& c : text) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

/// "gyro-capture (pid 1234" from "1234 gyro-capture".
std::string holder_text(const std::string& line) {
  if (line.empty()) return "another process (it has not written its pid yet";
  const auto space = line.find(' ');
  if (space == std::string::npos) return fmt::format("a process (pid {}", line);
  return fmt::format("{} (pid {}", line.substr(space + 1), line.substr(0, space));
}

}  // namespace

Result<DirLock> DirLock::acquire(const fs::path& dir, std::string_view program) {
  const fs::path path = dir / kFileName;
  // A few rounds: the holder may remove the file between our open and our
  // flock (we then hold a lock on a name that no longer leads to it).
  for (int attempt = 0; attempt < 16; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
      const int err = errno;
      if (err == ELOOP) {
        return make_error(Errc::io_error,
                          fmt::format("{}: the output directory's lock file is a symlink: refused "
                                      "(remove it if no campaign uses {})",
                                      path.string(), dir.string()));
      }
      return make_error(Errc::io_error, fmt::format("{}: cannot create the output directory's lock file: {}",
                                                    path.string(), std::strerror(err)));
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_nlink != 1) {
      ::close(fd);
      return make_error(Errc::io_error,
                        fmt::format("{}: the output directory's lock file is not a regular file "
                                    "with one link: refused (remove it if no campaign uses {})",
                                    path.string(), dir.string()));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string line = err == EWOULDBLOCK ? first_line(fd) : std::string();
      ::close(fd);  // never unlinked: the file is the holder's
      if (err == EWOULDBLOCK) {
        return make_error(
            Errc::io_error,
            fmt::format("{}: in use by {}; lock file {}): one campaign per output directory, wait "
                        "for it to finish or choose another --out",
                        dir.string(), holder_text(line), path.string()));
      }
      return make_error(Errc::io_error,
                        fmt::format("{}: cannot lock: {}", path.string(), std::strerror(err)));
    }
    struct stat now {};
    if (::stat(path.c_str(), &now) != 0 || now.st_dev != st.st_dev || now.st_ino != st.st_ino) {
      ::close(fd);  // the holder removed it meanwhile: lock the new one
      continue;
    }
    DirLock lock;
    lock.path_ = path;
    lock.fd_ = fd;
    lock.taken_over_ = first_line(fd);
    const std::string text = fmt::format("{} {}\n", ::getpid(), program);
    if (::ftruncate(fd, 0) != 0 ||
        ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
      const int err = errno;
      return make_error(Errc::io_error,
                        fmt::format("{}: cannot write the lock file: {}", path.string(), std::strerror(err)));
    }
    return lock;
  }
  return make_error(Errc::io_error, fmt::format("{}: the lock file keeps being replaced: another campaign is "
                                                "starting there; choose another --out",
                                                path.string()));
}

DirLock::DirLock(DirLock&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      taken_over_(std::move(other.taken_over_)) {}

DirLock& DirLock::operator=(DirLock&& other) noexcept {
  if (this != &other) {
    release();
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    taken_over_ = std::move(other.taken_over_);
  }
  return *this;
}

DirLock::~DirLock() { release(); }

void DirLock::release() noexcept {
  if (fd_ < 0) return;
  // Removed while the flock is still held (see dir_lock.h), and only when
  // the name still leads to our file.
  struct stat mine {};
  struct stat named {};
  if (::fstat(fd_, &mine) == 0 && ::stat(path_.c_str(), &named) == 0 && mine.st_dev == named.st_dev &&
      mine.st_ino == named.st_ino) {
    ::unlink(path_.c_str());
  }
  ::close(fd_);
  fd_ = -1;
}

}  // namespace gyro::capture
