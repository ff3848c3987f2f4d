// gyro/poll_window.h: the poll path's reply window (the arrow frames ->
// samples of a polling campaign): one decoded reply in, one reading or a
// counted reason out (PollEvent), and whether the window timed out. What the
// rules mean for a user: docs/capture.md, "Late replies".
//
//   gyro::PollWindow window({.live = true, .max_consecutive_timeouts = 40});
//   window.begin_run(/*extended=*/true);
//   if (window.open(sent) == gyro::PollSlot::request) send_request();
//   auto out = window.on_reply(frame);           // each frame decoded in it
//   if (out.event == gyro::PollEvent::reading) log(out.reading);
//   if (window.is_open()) out = window.close();  // its timeout or silence came
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "gyro/frame_decoder.h"

namespace gyro {

/// Windows in a row that time out with only stale replies of one lag before
/// the run is out of step (PollEvent::out_of_step).
inline constexpr int kOutOfStepWindows = 8;

/// How a PollWindow judges replies.
struct PollWindowConfig {
  /// A live port (true) or a recorded stream replayed (false). Live, a paper
  /// reply is held until its window closes (a second paper frame in the
  /// window shows the first was late), and a run's first extended reply that
  /// follows timed-out windows is checked by a probe slot. A recording has no
  /// gaps: each reply is taken as it comes.
  bool live = true;
  /// Windows in a row without a reply before close() says
  /// PollEvent::stopped_answering (>= 1).
  int max_consecutive_timeouts = 40;
};

/// One reading of a run.
struct PollReading {
  std::uint64_t seq = 0;          ///< index of the reading in its run, from 0
  double t_s = 0;                 ///< the window's open() time minus that of the run's first reading, s
  double yaw_deg = 0;             ///< yaw, degrees (binary16 exactly, or micro-degrees x 1e-6)
  std::optional<double> t_dev_s;  ///< extended frame: device clock, unwrapped, since the first reading, s
};

/// What a slot is to send (PollWindow::open).
enum class PollSlot {
  request,  ///< send the poll request now
  probe,    ///< send nothing and listen for the whole slot: a reply in it is late
};

/// What a reply (on_reply) or the end of a window (close) amounts to.
enum class PollEvent {
  reading,      ///< the request's reading (PollOutcome::reading); the window closed
  stale,        ///< a late reply to an earlier request (older seq), dropped; the window stays open
  held,         ///< live paper reply kept until close(); the window stays open
  not_a_reply,  ///< not the run's poll frame (paper / extended): ignored; the window stays open
  invalid,      ///< no reading (NaN while calibrating, a flag, out of range); the window closed
  probe_next,   ///< the run's first reply came after timeouts: not taken, the next slot is a probe
  timeout,      ///< close(): no reply in the window
  probe_quiet,  ///< close() of a quiet probe slot: the first reply was on time, the run goes on
  // The run can no longer be trusted: cut it and do it again (reason says why).
  device_restarted,  ///< calibrating / uncalibrated flag or NaN after the run's first reading
  sensor_fault,      ///< the extended reply's sensor-fault flag (I2C)
  replies_late,      ///< a reply, or stale bytes, in a probe slot: replies come later than their windows
  out_of_step,       ///< kOutOfStepWindows timed-out windows in a row with only stale replies of one lag
  // The run fails.
  stopped_answering,  ///< close(): max_consecutive_timeouts windows in a row without a reply
};

/// One outcome of on_reply() or close().
struct PollOutcome {
  PollEvent event = PollEvent::timeout;
  PollReading reading;  ///< event == reading only
  std::string reason;   ///< the run-ending events: why, in a phrase ("the device restarted ...")
};

/// What the window counted, over every run since construction.
struct PollCounts {
  std::uint64_t timeouts = 0;         ///< request windows closed without a reply
  std::uint64_t invalid_replies = 0;  ///< replies that were no reading (invalid, restart and fault events)
  std::uint64_t stale_replies =
      0;                          ///< late replies dropped: older seq, a 2nd paper frame, a reply in a probe
  std::uint64_t out_of_step = 0;  ///< out_of_step and replies_late events
  int consecutive_timeouts = 0;   ///< in the current run (begin_run resets it)
};

/// The reply window of a polling run. A campaign sends one request per slot
/// and listens for its reply until the window's reply timeout; PollWindow
/// decides, for each frame decoded in the window, whether it is the
/// request's reading, a late reply to an earlier request, no reading at all,
/// or a sign that the run can no longer be trusted (the device restarted, a
/// sensor fault, replies that come later than their windows). It owns the
/// extended frame's seq reference, the out-of-step streak, the device-clock
/// unwrap and the yaw conversion. It touches no port and no clock: the
/// caller says when each window opens and closes.
class PollWindow {
 public:
  explicit PollWindow(PollWindowConfig config = {}) noexcept;

  /// A run starts: forgets the seq reference, the first reading, the device
  /// clock and any open window or pending probe. `extended`: the run polls
  /// with the extended frame (else the paper frame). Counts are kept.
  void begin_run(bool extended) noexcept;

  /// Opens the window of the slot whose request leaves at `at` (the caller's
  /// monotonic clock; the readings' t_s counts from it). Closes nothing: a
  /// window still open must be close()d first. Returns what to send.
  PollSlot open(std::chrono::nanoseconds at) noexcept;

  /// A frame decoded during the run's polling. With the window closed it is
  /// not_a_reply (it belongs to no request). With the window open:
  /// - extended run: an ExtendedFrame whose seq is older than expected
  ///   (modulo 2^16) is stale, unless it carries the calibrating,
  ///   uncalibrated or sensor-fault flag; the first reply of a run, or a
  ///   newer seq, sets the reference; a reply in a probe slot is
  ///   replies_late;
  /// - paper run, live: held (a second one in the window counts the first as
  ///   stale and replaces it); replayed: judged at once.
  PollOutcome on_reply(const Frame& frame);

  /// The window's time is up (its reply timeout, or the silence that ends a
  /// probe slot). Returns the held paper reply's outcome if there is one,
  /// else timeout (the expected seq moves on by one: the device counted the
  /// reply it sent), stopped_answering, out_of_step, or, for a probe slot,
  /// probe_quiet / replies_late. The window must be open.
  PollOutcome close();

  /// Closes the window with no outcome (the run was cut, the port went away):
  /// a held reply is dropped.
  void abandon() noexcept;

  /// Bytes that were no reply: flushed unread before a request, or received
  /// with no window open. Bytes seen after a probe was decided prove the
  /// replies late (close() of the probe slot).
  void on_stale_bytes(std::size_t count) noexcept;

  /// True between open() and the outcome that closes the window.
  [[nodiscard]] bool is_open() const noexcept { return open_; }
  /// The counters so far.
  [[nodiscard]] const PollCounts& counts() const noexcept { return counts_; }

 private:
  PollOutcome take(const Frame& frame);
  PollOutcome take_extended(const wire::ExtendedFrame& ext);
  PollOutcome take_paper(const wire::PaperFrame& paper);
  PollOutcome reading(double yaw_deg, std::optional<std::uint32_t> t_us);
  bool stale_by_seq(const wire::ExtendedFrame& ext) noexcept;
  PollOutcome late();

  PollWindowConfig config_;
  PollCounts counts_;
  bool extended_ = false;
  bool open_ = false;
  std::chrono::nanoseconds sent_{};            ///< open() time of the open window
  std::optional<wire::PaperFrame> held_;       ///< live paper reply kept until the window closes
  std::optional<std::uint16_t> expected_seq_;  ///< seq the open window's reply should carry
  int unanchored_timeouts_ = 0;                ///< windows of this run timed out before its seq was known
  bool probe_next_ = false;                    ///< the next slot sends no request
  bool probe_window_ = false;                  ///< the open window had no request: a reply in it is late
  bool stale_since_probe_ = false;             ///< stale bytes since the probe was decided
  std::optional<std::uint16_t> stale_lag_;     ///< lag of this window's stale replies (one lag seen)
  bool stale_mixed_ = false;                   ///< this window saw stale replies of different lags
  std::optional<std::uint16_t> streak_lag_;    ///< lag of the windows counted in out_of_step_streak_
  int out_of_step_streak_ = 0;                 ///< windows in a row timed out with only stale replies
  std::uint64_t run_readings_ = 0;             ///< readings handed out this run
  bool have_first_ = false;                    ///< the run has its first reading
  std::chrono::nanoseconds first_sent_{};      ///< open() time of the run's first reading
  std::uint32_t last_t_us_ = 0;                ///< device clock of the last reading
  std::uint64_t dev_us_ = 0;                   ///< unwrapped device time since the first reading
};

}  // namespace gyro
