// live_port.h: the serial port of a live campaign, its one edge to the
// device. It writes the session's requests, reads what the port holds when
// the reactor says it is readable, drops stale input before a request,
// records every byte it reads for --raw-out, and after the port is lost
// reopens it (lock included) with a backoff. What the bytes mean and when
// to read them is the caller's (live.cpp drives the Session).
//
//   LivePort port(io, "/dev/ttyUSB0", std::move(*locked));
//   port.wait_readable([&](std::optional<std::string> error) {
//     if (error) return lost(*error);
//     LivePort::Read r = port.read_now();   // recorded for --raw-out already
//     session.on_bytes(r.bytes, now);
//   });
#pragma once

// <utility> before any Boost.Asio header (Boost 1.74 + GCC 12 in C++20).
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "capture_host.h"
#include "gyro/result.h"
#include "port.h"

namespace gyro::capture {

class LivePort {
 public:
  /// Takes the open, locked port; `name` is the path the user gave (in
  /// messages, and reopened by reopen()).
  LivePort(boost::asio::io_context& io, std::string name, LockedPort port);
  LivePort(const LivePort&) = delete;
  LivePort& operator=(const LivePort&) = delete;

  /// Records every byte read from now on into `path` (RawRecorder::open's
  /// rules); the path recorded into.
  Result<std::string> open_raw(const std::string& path, bool keep_existing);
  /// Flushes and closes the --raw-out file (no-op without one).
  Result<void> close_raw();

  [[nodiscard]] bool is_open() const noexcept { return serial_.is_open(); }
  /// The device the name resolved to, and the lock file held; empty while
  /// the port is dropped.
  [[nodiscard]] std::string device() const;
  [[nodiscard]] std::string lock_path() const;

  /// Writes all of `bytes`, blocking (a request is a few bytes); the
  /// message ("NAME: write failed: ...") when that fails.
  std::optional<std::string> send(std::span<const std::uint8_t> bytes);

  /// Calls `handler` once: with no error when the port is readable, with
  /// the reason when the wait failed. Never called after cancel() or drop().
  void wait_readable(std::function<void(std::optional<std::string>)> handler);

  struct Read {
    std::vector<std::uint8_t> bytes;        ///< what the port held, in order
    std::optional<std::string> port_error;  ///< the port failed after `bytes`
    std::optional<std::string> raw_error;   ///< recording `bytes` for --raw-out failed
  };
  /// What the port holds now, without blocking, recorded for --raw-out.
  /// Empty when the port is dropped.
  Read read_now();

  /// Input that came before the request about to be sent is stale: reads it
  /// (recorded for --raw-out) and discards what the driver still buffers.
  /// The number of bytes read; a failed recording in `raw_error`. A port
  /// error is not reported here: the next wait_readable() sees it.
  std::size_t flush_stale(std::optional<std::string>& raw_error);

  /// Closes the port and releases its lock, so that reopen() (or another
  /// process) can take it again. Pending waits are cancelled.
  void drop();

  /// After drop(): tries to open `name` again after 100 ms, doubling the
  /// pause up to 2 s, with the same baud and lock directory, until it opens
  /// (`reopened(seconds since drop)`, the port readable again and the
  /// adapter asked for low latency) or more than `limit_s` seconds have
  /// passed since drop() (`gave_up(message)`).
  void reopen(double limit_s, int baud, const std::string& lock_dir, std::function<void(double)> reopened,
              std::function<void(std::string)> gave_up);

  /// Cancels every pending wait (the campaign is over).
  void cancel();

 private:
  using Clock = std::chrono::steady_clock;
  void try_reopen();

  std::string name_;
  std::optional<LockedPort> port_;
  boost::asio::posix::stream_descriptor serial_;  // the tty (termios set by LockedPort)
  boost::asio::steady_timer reconnect_;
  RawRecorder raw_;
  Clock::time_point lost_at_{};
  std::chrono::milliseconds backoff_{100};
  double limit_s_ = 0;
  int baud_ = 0;
  std::string lock_dir_;
  std::function<void(double)> reopened_;
  std::function<void(std::string)> gave_up_;
};

}  // namespace gyro::capture
