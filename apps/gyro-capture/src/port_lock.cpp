#include "port_lock.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <optional>
#include <utility>

namespace gyro::capture {
namespace {

// Closes a descriptor on every path out, and never unlinks: a refused
// acquire must leave the holder's file alone.
class FdGuard {
 public:
  explicit FdGuard(int fd) noexcept : fd_(fd) {}
  FdGuard(const FdGuard&) = delete;
  FdGuard& operator=(const FdGuard&) = delete;
  ~FdGuard() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] int get() const noexcept { return fd_; }
  int release() noexcept { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

std::string read_content(int fd) {
  std::array<char, 64> buf{};
  const ssize_t n = ::pread(fd, buf.data(), buf.size(), 0);
  return n > 0 ? std::string(buf.data(), static_cast<std::size_t>(n)) : std::string();
}

// The pid of a UUCP lock file's content ("      1234\n"; leading and
// trailing blanks allowed), or nullopt when it is not one.
std::optional<long> parse_pid(const std::string& content) {
  std::size_t b = 0, e = content.size();
  while (b < e && std::isspace(static_cast<unsigned char>(content[b])) != 0) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(content[e - 1])) != 0) --e;
  if (b == e || e - b > 10) return std::nullopt;
  long pid = 0;
  for (std::size_t i = b; i < e; ++i) {
    if (std::isdigit(static_cast<unsigned char>(content[i])) == 0) return std::nullopt;
    pid = pid * 10 + (content[i] - '0');
  }
  if (pid <= 0) return std::nullopt;
  return pid;
}

bool process_alive(long pid) {
  // EPERM: it exists, and belongs to someone else.
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += c;
    }
  }
  return out;
}

std::string holder(long pid) {
  const std::string name = process_name(pid);
  return name.empty() ? fmt::format("process {}", pid) : fmt::format("process {} ({})", pid, name);
}

Error refused(const std::string& path, const std::string& why) {
  return Error{Errc::io_error, fmt::format("{}: {}: refused", path, why)};
}

}  // namespace

std::string process_name(long pid) {
  std::ifstream in(fmt::format("/proc/{}/comm", pid));
  std::string name;
  if (!in || !std::getline(in, name)) return {};
  return escaped(name);
}

Result<PortLockFile> PortLockFile::acquire(const std::string& path) {
  for (int attempt = 0; attempt < 10; ++attempt) {
    // O_NOFOLLOW: a symlink at the path is refused, not followed (root in a
    // 1777 directory would otherwise truncate whatever it points at).
    // O_NONBLOCK: a FIFO planted there cannot block us.
    FdGuard fd(::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644));
    if (fd.get() < 0) {
      if (errno == ELOOP) return refused(path, "the lock file is a symbolic link");
      return Error{Errc::io_error,
                   fmt::format("{}: cannot create the lock file: {}", path, std::strerror(errno))};
    }
    struct stat held {};
    if (::fstat(fd.get(), &held) != 0) {
      return Error{Errc::io_error, fmt::format("{}: fstat: {}", path, std::strerror(errno))};
    }
    if (!S_ISREG(held.st_mode)) return refused(path, "the lock file is not a regular file");
    if (held.st_nlink != 1) {
      return refused(path,
                     fmt::format("the lock file has {} hard links (a lock file has one)", held.st_nlink));
    }
    if (::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) {
      if (errno != EWOULDBLOCK) {
        return Error{Errc::io_error, fmt::format("{}: flock: {}", path, std::strerror(errno))};
      }
      const auto pid = parse_pid(read_content(fd.get()));
      return Error{Errc::io_error, fmt::format("in use by {} (lock file {})",
                                               pid ? holder(*pid) : std::string("another process"), path)};
    }
    // The holder removes the file while it still holds the flock: make sure
    // the path still names the file we locked, else try again.
    struct stat named {};
    if (::lstat(path.c_str(), &named) != 0 || named.st_ino != held.st_ino || named.st_dev != held.st_dev) {
      continue;
    }
    PortLockFile lock;
    lock.path_ = path;
    const std::string content = read_content(fd.get());
    if (const auto pid = parse_pid(content); pid && *pid != ::getpid()) {
      if (process_alive(*pid)) {
        // A tool that writes its pid and holds no flock (minicom, cu,
        // picocom): the UUCP convention says the port is theirs.
        return Error{Errc::io_error,
                     fmt::format("in use by {} (lock file {}, written by a program that keeps "
                                 "no flock; remove it only if that process does not use the port)",
                                 holder(*pid), path)};
      }
      lock.notes_.push_back(
          fmt::format("{}: took over the stale lock of process {} (no longer running)", path, *pid));
    } else if (!pid && !content.empty()) {
      lock.notes_.push_back(fmt::format("{}: took over a lock file that holds no pid and no lock", path));
    }
    const std::string mine = fmt::format("{:>10}\n", ::getpid());  // the UUCP lock file format
    if (::ftruncate(fd.get(), 0) != 0 ||
        ::pwrite(fd.get(), mine.data(), mine.size(), 0) != static_cast<ssize_t>(mine.size())) {
      // Ours now (flock held, path checked): removing it is right.
      const int e = errno;
      ::unlink(path.c_str());
      return Error{Errc::io_error, fmt::format("{}: cannot write the lock file: {}", path, std::strerror(e))};
    }
    lock.fd_ = fd.release();
    return lock;
  }
  return Error{Errc::io_error, fmt::format("{}: the lock file keeps changing", path)};
}

PortLockFile::PortLockFile(PortLockFile&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)), path_(std::move(o.path_)), notes_(std::move(o.notes_)) {}

PortLockFile& PortLockFile::operator=(PortLockFile&& o) noexcept {
  if (this != &o) {
    release();
    fd_ = std::exchange(o.fd_, -1);
    path_ = std::move(o.path_);
    notes_ = std::move(o.notes_);
  }
  return *this;
}

PortLockFile::~PortLockFile() { release(); }

void PortLockFile::release() noexcept {
  if (fd_ < 0) return;
  // Remove the file while still holding the flock (a waiting process then
  // retries on the new path), and only if the path is still ours: a file
  // someone put in its place is not ours to delete.
  struct stat held {
  }, named{};
  if (::fstat(fd_, &held) == 0 && ::lstat(path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
      held.st_dev == named.st_dev) {
    ::unlink(path_.c_str());
  }
  ::flock(fd_, LOCK_UN);
  ::close(fd_);
  fd_ = -1;
}

}  // namespace gyro::capture
