// schedule.h: the drift-free poll schedule of gyro-capture.
//
// Request k of a run is due at t0 + k * interval (deadline += interval),
// never at "the last request + interval": a late wake-up (the OS, a slow
// disk write) delays that one request, not every one after it. When the
// program falls more than one whole interval behind (suspended, a stalled
// port), the missed slots are skipped and counted, rather than sent in a
// burst that would pile replies on the line.
//
// Pure arithmetic on a caller-given clock (nanoseconds since any epoch), so
// it is tested with a fake clock; the Asio edge turns deadline() into a
// steady_timer expiry.
#pragma once

#include <chrono>
#include <cstdint>

namespace gyro::capture {

/// Time on the caller's monotonic clock (nanoseconds since its epoch).
using Time = std::chrono::nanoseconds;
/// A span of time, nanoseconds.
using Duration = std::chrono::nanoseconds;

/// Deadlines t0 + k * interval for k = 0, 1, 2, ...
class PollSchedule {
 public:
  /// A schedule whose slot 0 is due at `t0`; `interval` must be > 0 (a
  /// non-positive interval is treated as 1 ns so the schedule still advances).
  PollSchedule(Time t0, Duration interval) noexcept
      : t0_(t0), interval_(interval.count() > 0 ? interval : Duration{1}) {}

  /// When the current slot is due.
  [[nodiscard]] Time deadline() const noexcept { return t0_ + interval_ * static_cast<std::int64_t>(slot_); }

  /// The current slot's index k.
  [[nodiscard]] std::uint64_t slot() const noexcept { return slot_; }

  /// Moves to the next slot that is not already more than one interval
  /// overdue at `now` (normally k + 1). Returns the number of slots skipped
  /// (0 when on time).
  std::uint64_t advance(Time now) noexcept {
    ++slot_;
    std::uint64_t skipped = 0;
    while (now - deadline() >= interval_) {
      ++slot_;
      ++skipped;
    }
    skipped_ += skipped;
    return skipped;
  }

  /// Slots skipped so far because the caller fell behind.
  [[nodiscard]] std::uint64_t skipped() const noexcept { return skipped_; }

  /// The interval between slots.
  [[nodiscard]] Duration interval() const noexcept { return interval_; }

 private:
  Time t0_;
  Duration interval_;
  std::uint64_t slot_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace gyro::capture
