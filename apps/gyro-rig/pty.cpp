// pty.cpp: see pty.h.
#include "pty.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <utility>

namespace gyro::rig {

namespace {

Error sys_error(const std::string& what) {
  return make_error(Errc::io_error, fmt::format("{}: {}", what, std::strerror(errno)));
}

}  // namespace

Result<Pty> Pty::open(const std::string& link) {
  Pty p;
  p.master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (p.master_ < 0) return sys_error("posix_openpt");
  if (::grantpt(p.master_) != 0 || ::unlockpt(p.master_) != 0) return sys_error("grantpt/unlockpt");
  const char* name = ::ptsname(p.master_);
  if (name == nullptr) return sys_error("ptsname");
  p.slave_path_ = name;
  p.slave_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (p.slave_ < 0) return sys_error(fmt::format("open {}", p.slave_path_));
  termios t{};
  if (::tcgetattr(p.slave_, &t) != 0) return sys_error("tcgetattr");
  ::cfmakeraw(&t);
  ::cfsetispeed(&t, B115200);
  ::cfsetospeed(&t, B115200);
  if (::tcsetattr(p.slave_, TCSANOW, &t) != 0) return sys_error("tcsetattr");
  if (!link.empty()) {
    struct stat st {};
    if (::lstat(link.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        return make_error(Errc::io_error, fmt::format("--link {}: exists and is not a symlink", link));
      }
      ::unlink(link.c_str());
    }
    if (::symlink(p.slave_path_.c_str(), link.c_str()) != 0) return sys_error(fmt::format("symlink {}", link));
    p.link_ = link;
  }
  return p;
}

Pty::Pty(Pty&& other) noexcept
    : master_(std::exchange(other.master_, -1)),
      slave_(std::exchange(other.slave_, -1)),
      slave_path_(std::move(other.slave_path_)),
      link_(std::move(other.link_)) {
  other.link_.clear();
}

Pty& Pty::operator=(Pty&& other) noexcept {
  if (this != &other) {
    close();
    master_ = std::exchange(other.master_, -1);
    slave_ = std::exchange(other.slave_, -1);
    slave_path_ = std::move(other.slave_path_);
    link_ = std::move(other.link_);
    other.link_.clear();
  }
  return *this;
}

Pty::~Pty() { close(); }

void Pty::close() noexcept {
  if (!link_.empty()) {
    char target[4096];
    const ssize_t n = ::readlink(link_.c_str(), target, sizeof target - 1);
    if (n > 0) {
      target[n] = '\0';
      if (slave_path_ == target) ::unlink(link_.c_str());
    }
    link_.clear();
  }
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
  slave_ = master_ = -1;
}

}  // namespace gyro::rig
