// The serial port edge of a live campaign (see live_port.h).
#include "live_port.h"

#include <fmt/format.h>
#include <termios.h>

#include <algorithm>
#include <boost/asio/write.hpp>

#include "usb_adapter.h"

namespace gyro::capture {

namespace asio = boost::asio;

LivePort::LivePort(asio::io_context& io, std::string name, LockedPort port)
    : name_(std::move(name)), port_(std::move(port)), serial_(io), reconnect_(io) {
  serial_.assign(port_->release_fd());
}

Result<std::string> LivePort::open_raw(const std::string& path, bool keep_existing) {
  return raw_.open(path, keep_existing);
}

Result<void> LivePort::close_raw() { return raw_.close(); }

std::string LivePort::device() const { return port_ ? port_->device() : std::string(); }
std::string LivePort::lock_path() const { return port_ ? port_->lock_path() : std::string(); }

std::optional<std::string> LivePort::send(std::span<const std::uint8_t> bytes) {
  boost::system::error_code ec;
  asio::write(serial_, asio::buffer(bytes.data(), bytes.size()), ec);
  if (ec) return fmt::format("{}: write failed: {}", name_, ec.message());
  return std::nullopt;
}

void LivePort::wait_readable(std::function<void(std::optional<std::string>)> handler) {
  serial_.async_wait(asio::posix::descriptor_base::wait_read,
                     [handler = std::move(handler)](const boost::system::error_code& ec) {
                       if (ec == asio::error::operation_aborted) return;
                       handler(ec ? std::optional<std::string>(ec.message()) : std::nullopt);
                     });
}

LivePort::Read LivePort::read_now() {
  Read r;
  if (!serial_.is_open()) return r;
  r.port_error = read_available(serial_.native_handle(), r.bytes);
  if (!r.bytes.empty()) {
    if (auto ok = raw_.append(r.bytes); !ok) r.raw_error = ok.error().message;
  }
  return r;
}

std::size_t LivePort::flush_stale(std::optional<std::string>& raw_error) {
  if (!serial_.is_open()) return 0;
  std::vector<std::uint8_t> bytes;
  if (!read_available(serial_.native_handle(), bytes)) ::tcflush(serial_.native_handle(), TCIFLUSH);
  if (auto ok = raw_.append(bytes); !ok) raw_error = ok.error().message;
  return bytes.size();
}

void LivePort::drop() {
  boost::system::error_code ignored;
  serial_.close(ignored);
  port_.reset();  // release the lock file too: the reopen takes it again
  lost_at_ = Clock::now();
}

void LivePort::reopen(double limit_s, int baud, const std::string& lock_dir,
                      std::function<void(double)> reopened, std::function<void(std::string)> gave_up) {
  limit_s_ = limit_s;
  baud_ = baud;
  lock_dir_ = lock_dir;
  reopened_ = std::move(reopened);
  gave_up_ = std::move(gave_up);
  backoff_ = std::chrono::milliseconds(100);
  try_reopen();
}

void LivePort::try_reopen() {
  reconnect_.expires_after(backoff_);
  reconnect_.async_wait([this](const boost::system::error_code& ec) {
    if (ec) return;
    auto port = LockedPort::open(name_, baud_, lock_dir_);
    const double gone_s = std::chrono::duration<double>(Clock::now() - lost_at_).count();
    if (!port) {
      if (gone_s > limit_s_) {
        gave_up_(fmt::format("{}: gone for more than {} s ({}); giving up", name_, limit_s_,
                             port.error().message));
        return;
      }
      backoff_ = std::min(backoff_ * 2, std::chrono::milliseconds(2000));
      try_reopen();
      return;
    }
    (void)request_low_latency(port->fd());  // a replugged adapter starts at its default timer
    port_.emplace(std::move(*port));
    boost::system::error_code aec;
    serial_.assign(port_->release_fd(), aec);
    if (aec) {
      gave_up_(fmt::format("{}: {}", name_, aec.message()));
      return;
    }
    reopened_(gone_s);
  });
}

void LivePort::cancel() {
  boost::system::error_code ec;
  reconnect_.cancel();
  serial_.cancel(ec);
}

}  // namespace gyro::capture
