#include "port.h"

#include <fcntl.h>
#include <fmt/format.h>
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
    return make_error(Errc::invalid_argument,
                      fmt::format("--baud {}: not a rate this system's termios knows", baud));
  }
  std::array<char, PATH_MAX> real{};
  if (::realpath(path.c_str(), real.data()) == nullptr) {
    return make_error(errno == ENOENT ? Errc::not_found : Errc::io_error,
                      fmt::format("{}: {}", path, std::strerror(errno)));
  }
  LockedPort port;
  port.device_ = real.data();
  port.lock_path_ = lock_dir + "/" + lock_file_name(port.device_);

  // 1. The lock file (port_lock.h): a refusal leaves the holder's file alone.
  auto lock = PortLockFile::acquire(port.lock_path_);
  if (!lock) return make_error(lock.error().code, fmt::format("{}: {}", path, lock.error().message));
  port.lock_.emplace(std::move(*lock));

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
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 ||
      ::tcsetattr(port.fd_, TCSANOW, &tio) != 0) {
    return make_error(Errc::io_error, fmt::format("{}: cannot set raw mode at {} baud: {}", path, baud,
                                                  std::strerror(errno)));
  }
  ::tcflush(port.fd_, TCIOFLUSH);
  return port;
}

LockedPort::LockedPort(LockedPort&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)),
      lock_(std::exchange(o.lock_, std::nullopt)),
      device_(std::move(o.device_)),
      lock_path_(std::move(o.lock_path_)) {}

LockedPort& LockedPort::operator=(LockedPort&& o) noexcept {
  if (this != &o) {
    close_all();
    fd_ = std::exchange(o.fd_, -1);
    lock_ = std::exchange(o.lock_, std::nullopt);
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
  lock_.reset();
}

Result<void> set_port_baud(int fd, int baud) {
  speed_t speed{};
  if (!baud_constant(baud, speed))
    return make_error(Errc::invalid_argument,
                      fmt::format("{} baud: not a rate this system's termios knows", baud));
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0)
    return make_error(Errc::io_error, fmt::format("tcgetattr: {}", std::strerror(errno)));
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 ||
      ::tcsetattr(fd, TCSADRAIN, &tio) != 0)
    return make_error(Errc::io_error, fmt::format("cannot set {} baud: {}", baud, std::strerror(errno)));
  return {};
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
