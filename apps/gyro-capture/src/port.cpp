#include "port.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace gyro::capture {
namespace {

bool baud_constant(int baud, speed_t& out) {
  static constexpr std::array<std::pair<int, speed_t>, 16> kRates{{{9600, B9600},
                                                                  {19200, B19200},
                                                                  {38400, B38400},
                                                                  {57600, B57600},
                                                                  {115200, B115200},
                                                                  {230400, B230400},
                                                                  {460800, B460800},
                                                                  {500000, B500000},
                                                                  {576000, B576000},
                                                                  {921600, B921600},
                                                                  {1000000, B1000000},
                                                                  {1152000, B1152000},
                                                                  {1500000, B1500000},
                                                                  {2000000, B2000000},
                                                                  {3000000, B3000000},
                                                                  {4000000, B4000000}}};
  for (const auto& [b, c] : kRates) {
    if (b == baud) {
      out = c;
      return true;
    }
  }
  return false;
}

}  // namespace

std::string lock_file_name(const std::string& device) {
  std::string name = device;
  if (name.rfind("/dev/", 0) == 0) name = name.substr(5);
  for (char& c : name)
    if (c == '/') c = '_';
  return "LCK.." + name;
}

Result<LockedPort> LockedPort::open(const std::string& path, int baud, const std::string& lock_dir) {
  speed_t speed{};
  if (!baud_constant(baud, speed)) {
    return make_error(Errc::invalid_argument, fmt::format("--baud {}: not a rate this system's termios knows", baud));
  }
  std::array<char, PATH_MAX> real{};
  if (::realpath(path.c_str(), real.data()) == nullptr) {
    return make_error(errno == ENOENT ? Errc::not_found : Errc::io_error,
                      fmt::format("{}: {}", path, std::strerror(errno)));
  }
  LockedPort port;
  port.device_ = real.data();
  port.lock_path_ = lock_dir + "/" + lock_file_name(port.device_);

  // 1. The lock file. The holder unlinks it when done: after taking the
  // lock, check that the path still names the file we locked (else we hold
  // a lock on a removed file and must try again).
  for (int attempt = 0;; ++attempt) {
    port.lock_fd_ = ::open(port.lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (port.lock_fd_ < 0) {
      return make_error(Errc::io_error, fmt::format("{}: cannot create the lock file: {}", port.lock_path_,
                                                    std::strerror(errno)));
    }
    if (::flock(port.lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      std::array<char, 32> buf{};
      const ssize_t n = ::pread(port.lock_fd_, buf.data(), buf.size() - 1, 0);
      const long pid = n > 0 ? std::strtol(buf.data(), nullptr, 10) : 0;
      return make_error(Errc::io_error,
                        fmt::format("{}: in use by process {} (lock file {})", path,
                                    pid > 0 ? std::to_string(pid) : std::string("<unknown>"), port.lock_path_));
    }
    struct stat held {}, named {};
    if (::fstat(port.lock_fd_, &held) == 0 && ::stat(port.lock_path_.c_str(), &named) == 0 &&
        held.st_ino == named.st_ino && held.st_dev == named.st_dev) {
      break;
    }
    ::close(port.lock_fd_);
    port.lock_fd_ = -1;
    if (attempt >= 10) {
      return make_error(Errc::io_error, fmt::format("{}: the lock file keeps changing", port.lock_path_));
    }
  }
  const std::string pid = fmt::format("{:>10}\n", ::getpid());  // the UUCP lock file format
  if (::ftruncate(port.lock_fd_, 0) != 0 ||
      ::pwrite(port.lock_fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    return make_error(Errc::io_error,
                      fmt::format("{}: cannot write the lock file: {}", port.lock_path_, std::strerror(errno)));
  }

  // 2. The tty, exclusive.
  port.fd_ = ::open(port.device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (port.fd_ < 0) {
    const int e = errno;
    return make_error(e == ENOENT ? Errc::not_found : Errc::io_error,
                      fmt::format("{}: cannot open: {}{}", path, std::strerror(e),
                                  e == EBUSY ? " (another program holds it exclusively)" : ""));
  }
  if (!::isatty(port.fd_)) {
    return make_error(Errc::invalid_argument, fmt::format("{}: not a serial port (not a tty)", path));
  }
  if (::ioctl(port.fd_, TIOCEXCL) != 0) {
    return make_error(Errc::io_error, fmt::format("{}: TIOCEXCL: {}", path, std::strerror(errno)));
  }
  termios tio{};
  if (::tcgetattr(port.fd_, &tio) != 0) {
    return make_error(Errc::io_error, fmt::format("{}: tcgetattr: {}", path, std::strerror(errno)));
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB);
  tio.c_cc[VMIN] = 1;  // (0 makes a read with no data return 0, which Asio takes for end of file)
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 || ::tcsetattr(port.fd_, TCSANOW, &tio) != 0) {
    return make_error(Errc::io_error, fmt::format("{}: cannot set raw mode at {} baud: {}", path, baud,
                                                  std::strerror(errno)));
  }
  ::tcflush(port.fd_, TCIOFLUSH);
  return port;
}

LockedPort::LockedPort(LockedPort&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)),
      lock_fd_(std::exchange(o.lock_fd_, -1)),
      device_(std::move(o.device_)),
      lock_path_(std::move(o.lock_path_)) {}

LockedPort& LockedPort::operator=(LockedPort&& o) noexcept {
  if (this != &o) {
    close_all();
    fd_ = std::exchange(o.fd_, -1);
    lock_fd_ = std::exchange(o.lock_fd_, -1);
    device_ = std::move(o.device_);
    lock_path_ = std::move(o.lock_path_);
  }
  return *this;
}

LockedPort::~LockedPort() { close_all(); }

int LockedPort::release_fd() noexcept { return std::exchange(fd_, -1); }

void LockedPort::close_all() noexcept {
  if (fd_ >= 0) {
    ::ioctl(fd_, TIOCNXCL);
    ::close(fd_);
    fd_ = -1;
  }
  if (lock_fd_ >= 0) {
    // Remove the file while still holding the lock, so nobody takes a lock
    // on a file about to vanish... and a later holder just recreates it.
    ::unlink(lock_path_.c_str());
    ::flock(lock_fd_, LOCK_UN);
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
}

std::optional<std::string> read_available(int fd, std::vector<std::uint8_t>& out) {
  std::array<std::uint8_t, 4096> buf{};
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n > 0) {
      out.insert(out.end(), buf.begin(), buf.begin() + n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return std::nullopt;
    return n == 0 ? std::string("end of file") : std::string(std::strerror(errno));
  }
}

}  // namespace gyro::capture
