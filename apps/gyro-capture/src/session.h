// session.h: the capture campaign as a sans-IO state machine: the paper's
// protocol for each N and round (identify, recalibrate, poll, ask the die
// temperature), as docs/capture.md, "What it does, per run", describes it.
// It touches no port, file or clock and acts through a SessionHost (send,
// flush input, the run's log, prompt, note). Tests drive it with a fake
// clock and host; the Asio edge and the replay driver drive it for real.
//
//   Session s(config, host);      // config passed validate()
//   s.start(now);
//   s.on_bytes(bytes, now);       // whenever the device sends
//   s.on_timer(now);              // when next_deadline() has come
//   s.confirm(now);               // the operator did what prompt() asked
//   if (s.phase() == Phase::finished) use(s.outcome(), s.message());
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gyro/log.h"
#include "gyro/poll_window.h"
#include "gyro/result.h"
#include "reply_decoder.h"
#include "schedule.h"
#include "session_config.h"

namespace gyro::capture {

/// One reading of a run (seq, t_s, yaw_deg, t_dev_s: gyro/poll_window.h).
using Reading = gyro::PollReading;

/// What the session knows about a run when it starts.
struct RunStart {
  int samples = 0;        ///< N
  int round = 0;          ///< round number
  bool extended = false;  ///< readings carry t_dev_s
  /// Metadata the session knows (interval_ms, firmware, bias, ...), in
  /// order; the host adds its own (port, baud, started_at).
  std::vector<std::pair<std::string, std::string>> metadata;
  /// Metadata known only at the end of the run (temp_c_start, temp_c_end),
  /// written with their initial value and filled by
  /// SessionHost::fill_run_metadata() before end_run().
  std::vector<gyro::ReservedMetadata> reserved;
};

/// The outside world, as the session sees it.
class SessionHost {
 public:
  virtual ~SessionHost() = default;
  /// Discard whatever the port has buffered but not yet delivered; returns
  /// how many bytes were discarded, when the host can tell (0 otherwise).
  virtual std::size_t flush_input() = 0;
  /// Send bytes to the device.
  virtual void send(std::span<const std::uint8_t> bytes) = 0;
  /// A run starts: open its log. An error fails the campaign.
  virtual Result<void> begin_run(const RunStart& run) = 0;
  /// Append a reading to the open log. An error fails the campaign.
  virtual Result<void> write_reading(const Reading& reading) = 0;
  /// A reserved entry of the open run's log (RunStart::reserved) is known:
  /// `value` fits its width. An error fails the campaign. The default does
  /// nothing (hosts without files).
  virtual Result<void> fill_run_metadata(std::string_view key, std::string_view value) {
    (void)key;
    (void)value;
    return {};
  }
  /// The run ends: close the log; `completed` says whether it has all its
  /// readings (then it gets its final name) or was cut short (`reason`).
  virtual Result<void> end_run(bool completed, std::string_view reason) = 0;
  /// The operator must do something and then call Session::confirm().
  virtual void prompt(std::string_view text) = 0;
  /// A message for the operator or the journal.
  virtual void note(std::string_view text) = 0;
  /// The host's clock now (the timeline of start/on_bytes/on_timer), for
  /// the send time of a poll request, which closing the previous window
  /// (writing its row) can delay; nullopt (the default) when the host has
  /// no clock of its own (tests, replay): the call's `now` is used.
  virtual std::optional<Time> clock() { return std::nullopt; }
};

/// Where the session is.
enum class Phase {
  idle,           ///< start() not called yet
  identifying,    ///< waiting for the IdentityFrame
  calibrate_ack,  ///< recalibrate sent, waiting for its AckFrame
  calibrating,    ///< waiting for the CalibrationFrame
  busy_wait,      ///< the device said busy; resending soon
  prompting,      ///< waiting for the operator's confirm()
  polling,        ///< the run's readings
  temperature,    ///< the run's readings are in; waiting for the TemperatureFrame
  disconnected,   ///< the port is gone; waiting for link_restored()
  finished,       ///< done (see outcome())
};

/// A short name of a phase ("polling").
std::string_view phase_name(Phase phase) noexcept;

/// How the campaign ended.
enum class Outcome {
  running,    ///< not finished
  completed,  ///< every run complete
  stopped,    ///< stop() or the end of a replayed stream before the end
  failed,     ///< an error (message())
};

/// Counters for the UI, the journal and the tests.
struct SessionStats {
  std::uint64_t requests = 0;           ///< poll requests sent (campaign)
  std::uint64_t readings = 0;           ///< readings written (campaign)
  std::uint64_t timeouts = 0;           ///< poll requests without a reply (campaign)
  std::uint64_t invalid_replies = 0;    ///< replies that were no reading (NaN, flags)
  std::uint64_t unexpected_frames = 0;  ///< frames of a kind nobody asked for
  std::uint64_t stale_bytes = 0;        ///< bytes that arrived outside a reply window, or flushed
  std::uint64_t stale_replies =
      0;                          ///< late replies to an earlier request, dropped (seq, or a 2nd paper frame)
  std::uint64_t out_of_step = 0;  ///< runs cut because the device's seq fell behind for good
  std::uint64_t calibrations_rejected = 0;  ///< calibrations too unsteady to use (campaign)
  std::uint64_t skipped_slots = 0;          ///< poll slots skipped because the host fell behind
  std::uint64_t disconnects = 0;            ///< times the port went away (link_lost)
  std::uint64_t paused_slots = 0;           ///< poll slots not used while paused
  int consecutive_timeouts = 0;             ///< in the current run
  int runs_done = 0;                        ///< runs completed
  int runs_total = 0;                       ///< runs of this campaign (this invocation)
  int run_index = -1;                       ///< index into the run list of the current run
  int samples = 0;                          ///< N of the current run
  int round = 0;                            ///< round of the current run
  std::uint64_t run_readings = 0;           ///< readings of the current run
  double last_t_s = 0;                      ///< t_s of the last reading
  double last_yaw_deg = 0;                  ///< yaw of the last reading
  DecoderCounts decoder;                    ///< the decoder's counters
};

/// The campaign state machine.
class Session {
 public:
  /// A session over `host` (which must outlive it). The configuration must
  /// pass validate().
  Session(SessionConfig config, SessionHost& host);

  /// Starts the campaign at `now`.
  void start(Time now);
  /// Bytes arrived from the device at `now`.
  void on_bytes(std::span<const std::uint8_t> bytes, Time now);
  /// The time next_deadline() said has come (calling it early is harmless).
  void on_timer(Time now);
  /// The operator confirmed the prompt.
  void confirm(Time now);
  /// Stop now (signal, `q`): the current run is closed as cut short.
  void stop(std::string_view reason);
  /// Pauses (true) or resumes (false) the polling: while paused no request
  /// is sent and the schedule's slots pass unused (counted in
  /// paused_slots); the run's t_s keeps counting, so the pause shows as a
  /// gap in its log. Commands and calibrations are not paused.
  void set_paused(bool paused) noexcept { paused_ = paused; }
  [[nodiscard]] bool paused() const noexcept { return paused_; }
  /// The port went away (USB unplugged, the rig's disconnect): a run in
  /// progress is closed as cut short (its .partial keeps what arrived) and
  /// the session waits in Phase::disconnected.
  void link_lost(std::string_view reason);
  /// The port is back: the device is identified again (our firmware) or the
  /// operator prompted (paper firmware), and the interrupted run starts
  /// over from its calibration: data is never merged across the gap.
  void link_restored(Time now);
  /// The byte stream ended (a replayed file): a pending paper frame is
  /// confirmed; the campaign stops unless replies decoded ahead of their
  /// requests remain (then the driver goes on and calls again).
  void on_end_of_stream(Time now);

  /// When on_timer() wants to be called next; nullopt when nothing is timed
  /// (finished, or waiting for the operator).
  [[nodiscard]] std::optional<Time> next_deadline() const;
  /// True while the session waits for device bytes (a reply window or a
  /// command answer); the replay driver feeds bytes only then.
  [[nodiscard]] bool awaiting_bytes() const noexcept;

  [[nodiscard]] Phase phase() const noexcept { return phase_; }
  [[nodiscard]] Outcome outcome() const noexcept { return outcome_; }
  /// Why the campaign failed or stopped (empty while running / completed).
  [[nodiscard]] const std::string& message() const noexcept { return message_; }
  [[nodiscard]] SessionStats stats() const;
  /// The identity the device gave, if any.
  [[nodiscard]] const std::optional<wire::IdentityFrame>& identity() const noexcept { return identity_; }
  /// The p-quantile (0..1, nearest rank) of |actual - planned| request
  /// times over the campaign's poll requests so far (the first million);
  /// nullopt before the first request or for p outside [0, 1].
  [[nodiscard]] std::optional<Duration> schedule_error(double p) const;
  /// True when polls use the extended frame.
  [[nodiscard]] bool extended() const noexcept { return extended_; }

 private:
  void send_identify(Time now);
  void send_calibrate(Time now);
  void begin_polling(Time now);
  void send_poll(Time now);
  void close_window(Time now);
  void handle_frames(Time now);
  void handle_frame(const Frame& frame, Time now);
  void device_restarted(std::string reason, Time now);
  void handle_poll_reply(const Frame& frame, Time now);
  void handle_poll_outcome(const gyro::PollOutcome& out, Time now);
  void write_reading(const Reading& reading, Time now);
  void count_stale_bytes(std::size_t count);
  void finish_run(bool completed, std::string reason, Time now);
  /// The run has its readings: ask the temperature (live, our firmware) or
  /// complete it now.
  void run_readings_done(Time now);
  /// Fills the temperatures (when known) and completes the run.
  void complete_run(const wire::TemperatureFrame* t, Time now);
  void fail(std::string message);
  void next_run(Time now);
  std::vector<std::pair<std::string, std::string>> run_metadata() const;
  std::optional<double> stillness_limit_dps() const;
  bool reject_unsteady_calibration(const wire::CalibrationFrame& cal, Time now);

  SessionConfig config_;
  SessionHost& host_;
  ReplyDecoder decoder_;
  gyro::PollWindow window_;  ///< the poll replies -> readings (and their counters)
  std::vector<std::pair<int, int>> runs_;
  std::vector<Frame> frames_;
  std::vector<std::int64_t> schedule_errors_ns_;  ///< actual - planned of each poll request
  std::vector<Frame> backlog_;                    ///< replies decoded ahead of their request (replay)

  Phase phase_ = Phase::idle;
  Outcome outcome_ = Outcome::running;
  std::string message_;
  SessionStats stats_;
  bool run_open_ = false;
  bool extended_ = false;
  std::optional<wire::IdentityFrame> identity_;
  std::optional<wire::CalibrationFrame> calibration_;
  int rejections_ = 0;                    ///< calibrations rejected for the current run
  std::vector<double> rejected_sd_dps_;   ///< their stillness, for the failure message
  bool over_limit_replayed_ = false;      ///< replay: the recording polled after a rejected calibration
  bool temperature_unsupported_ = false;  ///< the firmware answered 'T' as an unknown command
  bool run_done_at_link_lost_ = false;    ///< link_lost() came while asking the temperature

  // Timers.
  Time phase_deadline_{};  ///< identify / ack / calibration / busy timeout
  int attempts_ = 0;
  int restarts_ = 0;     ///< device restarts in the current run
  bool paused_ = false;  ///< set_paused()
  std::optional<PollSchedule> schedule_;
  Time window_end_{};             ///< reply timeout of the open window
  std::optional<Time> quiet_at_;  ///< pending end_of_burst after the last byte
};

}  // namespace gyro::capture
