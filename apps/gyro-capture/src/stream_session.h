// stream_session.h: recording the firmware's raw rate stream, as a sans-IO
// state machine (the `gyro-capture stream` subcommand; the Allan deviation
// of the sensor itself, docs/allan.md). It identifies the device, starts the
// stream ('S', or 'M' for other channels than gz), hands every slot to the
// host and stops the stream; with `stream_baud` it switches the link first.
// The steps and their failures: docs/capture.md, "The raw rate stream".
//
// Driven like Session (session.h); it acts through a StreamHost (send
// bytes, begin / write / end the file, note):
//
//   StreamSession s(config, host);   // config passed validate()
//   s.start(now);
//   s.on_bytes(bytes, now);          // whenever the device sends
//   s.on_timer(now);                 // when next_deadline() has come
//   if (s.phase() == StreamPhase::finished) use(s.outcome(), s.message());
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gyro/frame_decoder.h"
#include "gyro/imu_log.h"
#include "gyro/rate_log.h"
#include "gyro/result.h"
#include "schedule.h"

namespace gyro::capture {

/// Everything that defines a rate stream recording.
struct StreamConfig {
  std::uint16_t interval_us = 5000;  ///< slot interval, wire::kMinIntervalUs..kMaxIntervalUs
  double seconds = 600;              ///< length of the recording (device time), > 0
  Duration command_timeout = std::chrono::milliseconds(500);  ///< identify / ack wait
  int identify_attempts = 8;                                  ///< identify requests before giving up
  /// The stream has stopped when no stream frame arrives for this long.
  Duration silence_limit = std::chrono::seconds(1);
  /// The channels to record (not empty): gz alone is the rate stream ('S'),
  /// any other set the IMU stream ('M').
  ImuChannels channels = ImuChannels().with(ImuChannel::gz);

  /// The link's speed for the stream: 0 none (the port's speed throughout),
  /// or wire::kBaudFast (the port must be at wire::kBaudDefault).
  std::uint32_t stream_baud = 0;
  /// At the stream baud, the longest time without a command to the device
  /// (well inside wire::kBaudFallbackMs).
  Duration keepalive = std::chrono::seconds(1);
  /// 'T's sent at the new speed before the switch is given up.
  int confirm_attempts = 4;

  /// Whether the channels need the IMU stream.
  [[nodiscard]] bool imu() const noexcept { return channels != ImuChannels().with(ImuChannel::gz); }
};

/// Checks a configuration; invalid_argument names the offending option.
Result<void> validate(const StreamConfig& config);

/// What the host needs to open the file.
struct StreamStart {
  std::uint16_t interval_us = 0;
  double lsb_per_dps = 0;  ///< from FS_SEL
  wire::IdentityFrame identity{};
  /// The channels; an IMU stream file (gyro/imu_log.h) unless gz alone (a
  /// rate stream file, gyro/rate_log.h).
  ImuChannels channels;
  /// The link's speed during the stream when it was switched (0: the port's).
  std::uint32_t switched_baud = 0;
};

/// The side effects of a StreamSession.
class StreamHost {
 public:
  virtual void send(std::span<const std::uint8_t> bytes) = 0;
  /// Switches the port to `baud` (bytes already sent go at the old speed).
  virtual Result<void> set_baud(std::uint32_t baud) = 0;
  virtual Result<void> begin(const StreamStart& start) = 0;
  /// A slot of the rate stream (channels gz alone).
  virtual Result<void> write(const RateSample& sample) = 0;
  /// A slot of the IMU stream (any other channel set).
  virtual Result<void> write(const ImuSample& sample) = 0;
  /// The recording ended; `completed` false keeps it partial.
  virtual Result<void> end(bool completed, std::string_view reason) = 0;
  virtual void note(std::string_view text) = 0;

 protected:
  ~StreamHost() = default;
};

/// Where the recording is.
enum class StreamPhase {
  identifying,
  switching,   ///< 'B' sent, waiting for its Ack at the old speed
  confirming,  ///< port switched, waiting for an answer at the new speed
  starting,
  streaming,
  stopping,
  restoring,  ///< 'B' 115200 sent after the stop, waiting for its Ack
  finished
};
/// How it ended.
enum class StreamOutcome { none, completed, stopped, failed };

/// Counters for progress lines and the summary.
struct StreamStats {
  std::uint64_t slots = 0;       ///< slots written (received + lost)
  std::uint64_t target = 0;      ///< slots the recording needs
  std::uint64_t received = 0;    ///< stream frames taken
  std::uint64_t lost = 0;        ///< slots written as lost (their frame never arrived)
  std::uint64_t stale = 0;       ///< stream frames behind the expected slot
  std::uint64_t keepalives = 0;  ///< 'T's sent to keep the fast link
  FrameDecoderStats decoder;     ///< resyncs, CRC failures, ...
};

/// The recording. It ends completed once `seconds` worth of slots (lost
/// ones too) are written and the stream's stop (and, when switched, the
/// link's return to 115200) is acknowledged or timed out; failed, with the reason in message(), when identify, the start or
/// the switch of the link is never answered or refused, the device reports
/// a sensor fault (Ack status 6), or no stream frame comes for
/// `silence_limit`; stopped after stop().
class StreamSession {
 public:
  StreamSession(StreamConfig config, StreamHost& host);

  void start(Time now);
  void on_bytes(std::span<const std::uint8_t> bytes, Time now);
  void on_timer(Time now);
  /// Ends early (signal, operator): asks the device to stop, the file stays partial.
  void stop(std::string_view reason, Time now);

  /// When on_timer must be called next (nullopt once finished).
  [[nodiscard]] std::optional<Time> next_deadline() const;
  [[nodiscard]] StreamPhase phase() const noexcept { return phase_; }
  [[nodiscard]] StreamOutcome outcome() const noexcept { return outcome_; }
  /// Why it failed or stopped (empty when it completed).
  [[nodiscard]] const std::string& message() const noexcept { return message_; }
  [[nodiscard]] StreamStats stats() const;

 private:
  void on_frame(const DecodedFrame& f, Time now);
  void send_identify(Time now);
  void send_baud(std::uint32_t baud, Time now);
  void send_keepalive(Time now);
  /// The next keep-alive: `keepalive` from now, or that much of slots.
  void arm_keepalive(Time now);
  void send_confirm(Time now);
  void begin_and_start(Time now);
  /// The stream's stop was acknowledged (or timed out): restore the baud, or finish.
  void after_stop(Time now);
  /// Puts the port back at wire::kBaudDefault (a failure is a note).
  void back_to_default();
  /// Puts the port back at wire::kBaudDefault, failing with `message`.
  void fail_back_to_default(std::string message);
  void send_stream_command(std::uint16_t interval_us, Time now);
  void take(const wire::RateFrame& r, Time now);
  void take(const wire::ImuFrame& m, Time now);
  /// Writes one slot (false when the session failed); counts it.
  template <typename Sample>
  bool put(const Sample& s);
  void after_slots(Time now);
  [[nodiscard]] std::uint8_t stream_command_byte() const noexcept;
  void finish(StreamOutcome outcome, std::string message);
  void fail(std::string message);

  StreamConfig config_;
  StreamHost& host_;
  FrameDecoder decoder_;
  std::optional<RateStreamAssembler> assembler_;
  std::optional<ImuStreamAssembler> imu_assembler_;
  StreamPhase phase_ = StreamPhase::identifying;
  StreamOutcome outcome_ = StreamOutcome::none;
  std::string message_;
  std::optional<Time> deadline_;
  int identify_sent_ = 0;
  bool begun_ = false;
  std::uint64_t slots_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t target_ = 0;
  Time last_frame_{};
  wire::IdentityFrame identity_{};
  double lsb_per_dps_ = 0;
  int confirm_sent_ = 0;
  bool fast_ = false;       // both ends at config_.stream_baud (proven)
  bool port_fast_ = false;  // the port at config_.stream_baud
  std::optional<Time> keepalive_at_;
  std::uint64_t keepalive_slot_ = 0;
  std::uint64_t keepalives_ = 0;
};

}  // namespace gyro::capture
