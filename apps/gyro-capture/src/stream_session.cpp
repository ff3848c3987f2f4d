// The rate stream recording state machine (see stream_session.h).
#include "stream_session.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gyro::capture {
namespace {

std::string status_text(std::uint8_t status) {
  switch (status) {
    case wire::kStatusOk:
      return "ok";
    case wire::kStatusUnknownCommand:
      return "unknown command (firmware without a rate stream?)";
    case wire::kStatusBadCrc:
      return "bad CRC";
    case wire::kStatusTruncated:
      return "truncated";
    case wire::kStatusOutOfRange:
      return "interval out of range";
    case wire::kStatusBusy:
      return "busy";
    case wire::kStatusSensorFault:
      return "sensor fault (the MPU6050 does not answer on I2C)";
    default:
      return fmt::format("status {}", status);
  }
}

}  // namespace

Result<void> validate(const StreamConfig& c) {
  if (c.interval_us < wire::kMinIntervalUs || c.interval_us > wire::kMaxIntervalUs)
    return make_error(Errc::invalid_argument,
                      fmt::format("--stream-interval-us must be in {}..{}, got {}", wire::kMinIntervalUs,
                                  wire::kMaxIntervalUs, c.interval_us));
  if (!(c.seconds > 0.0) || !std::isfinite(c.seconds) || c.seconds > 1e7)
    return make_error(Errc::invalid_argument,
                      fmt::format("--seconds must be in (0, 1e7], got {}", c.seconds));
  if (c.channels.empty()) return make_error(Errc::invalid_argument, "--channels: give at least one channel");
  if (c.stream_baud != 0 && c.stream_baud != wire::kBaudFast)
    return make_error(Errc::invalid_argument,
                      fmt::format("--stream-baud must be {} (or {}: no switch), got {}", wire::kBaudFast,
                                  wire::kBaudDefault, c.stream_baud));
  if (c.stream_baud != 0 &&
      (c.keepalive <= Duration::zero() || c.keepalive >= std::chrono::milliseconds(wire::kBaudFallbackMs) ||
       c.confirm_attempts < 1))
    return make_error(Errc::invalid_argument, "the keep-alive must be in (0, 3 s) and confirm_attempts >= 1");
  if (c.identify_attempts < 1) return make_error(Errc::invalid_argument, "identify_attempts must be >= 1");
  if (c.command_timeout <= Duration::zero() || c.silence_limit <= Duration::zero())
    return make_error(Errc::invalid_argument, "timeouts must be > 0");
  return {};
}

StreamSession::StreamSession(StreamConfig config, StreamHost& host) : config_(config), host_(host) {
  target_ = static_cast<std::uint64_t>(
      std::llround(config_.seconds * 1e6 / static_cast<double>(config_.interval_us)));
  if (target_ == 0) target_ = 1;
}

void StreamSession::start(Time now) { send_identify(now); }

void StreamSession::send_identify(Time now) {
  ++identify_sent_;
  const std::uint8_t b = wire::kCommandIdentify;
  host_.send(std::span<const std::uint8_t>(&b, 1));
  deadline_ = now + config_.command_timeout;
}

void StreamSession::send_baud(std::uint32_t baud, Time now) {
  std::uint8_t cmd[wire::kBaudCommandSize];
  wire::encode_baud_command(baud, cmd);
  host_.send(cmd);
  deadline_ = now + config_.command_timeout;
}

void StreamSession::send_keepalive(Time now) {
  const std::uint8_t b = wire::kCommandTemperature;
  host_.send(std::span<const std::uint8_t>(&b, 1));
  ++keepalives_;
  arm_keepalive(now);
}

void StreamSession::arm_keepalive(Time now) {
  keepalive_at_ = now + config_.keepalive;
  const auto per = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(config_.keepalive).count() / config_.interval_us);
  keepalive_slot_ = slots_ + std::max<std::uint64_t>(per, 1);
}

std::uint8_t StreamSession::stream_command_byte() const noexcept {
  return config_.imu() ? wire::kCommandImuStream : wire::kCommandStream;
}

void StreamSession::send_stream_command(std::uint16_t interval_us, Time now) {
  static_assert(wire::kStreamCommandSize == wire::kImuStreamCommandSize);
  std::uint8_t cmd[wire::kStreamCommandSize];
  if (config_.imu()) {
    wire::encode_imu_stream_command(interval_us, cmd);
  } else {
    wire::encode_stream_command(interval_us, cmd);
  }
  host_.send(cmd);
  deadline_ = now + config_.command_timeout;
}

void StreamSession::on_bytes(std::span<const std::uint8_t> bytes, Time now) {
  if (phase_ == StreamPhase::finished) return;
  decoder_.feed(bytes, [&](const DecodedFrame& f) { on_frame(f, now); });
}

void StreamSession::on_frame(const DecodedFrame& f, Time now) {
  if (phase_ == StreamPhase::finished) return;
  switch (phase_) {
    case StreamPhase::identifying:
      if (const auto* id = std::get_if<wire::IdentityFrame>(&f.frame)) {
        if (id->flags & wire::kFlagSensorFault) {
          fail("the device reports a sensor fault (the MPU6050 does not answer on I2C): check the wiring");
          return;
        }
        identity_ = *id;
        if (config_.stream_baud != 0) {
          phase_ = StreamPhase::switching;
          send_baud(config_.stream_baud, now);
        } else {
          begin_and_start(now);
        }
      }
      return;
    case StreamPhase::switching:
      if (const auto* a = std::get_if<wire::AckFrame>(&f.frame); a && a->command == wire::kCommandBaud) {
        if (a->status != wire::kStatusOk) {
          fail(
              fmt::format("the device refused the switch to {} baud ({}): the link stays at {} baud; record "
                          "without --stream-baud",
                          config_.stream_baud,
                          a->status == wire::kStatusOutOfRange ? std::string("a baud it does not make")
                          : a->status == wire::kStatusUnknownCommand
                              ? std::string("unknown command: a firmware without B")
                              : status_text(a->status),
                          wire::kBaudDefault));
          return;
        }
        if (auto ok = host_.set_baud(config_.stream_baud); !ok) {
          fail_back_to_default(
              fmt::format("cannot switch the port to {} baud: {}", config_.stream_baud, ok.error().message));
          return;
        }
        port_fast_ = true;
        // The Ack's last stop bit has left the device before it switched:
        // from here on both ends are meant to be at the new speed. A 'T'
        // proves it (bytes that crossed while they differed are garbage).
        phase_ = StreamPhase::confirming;
        send_confirm(now);
      }
      return;
    case StreamPhase::confirming:
      if (std::holds_alternative<wire::TemperatureFrame>(f.frame)) {
        fast_ = true;
        host_.note(fmt::format("the link is at {} baud", config_.stream_baud));
        begin_and_start(now);
      }
      return;
    case StreamPhase::starting:
      if (const auto* a = std::get_if<wire::AckFrame>(&f.frame); a && a->command == stream_command_byte()) {
        if (a->status != wire::kStatusOk) {
          fail(fmt::format("the device refused the {} stream: {}", config_.imu() ? "IMU" : "rate",
                           status_text(a->status)));
          return;
        }
        phase_ = StreamPhase::streaming;
        if (fast_) arm_keepalive(now);
        last_frame_ = now;
        deadline_ = now + config_.silence_limit;
      }
      return;  // rate frames before the ack are an older stream's
    case StreamPhase::streaming:
      if (const auto* r = std::get_if<wire::RateFrame>(&f.frame); r && !config_.imu()) {
        take(*r, now);
      } else if (const auto* m = std::get_if<wire::ImuFrame>(&f.frame); m && config_.imu()) {
        take(*m, now);
      } else if (const auto* a = std::get_if<wire::AckFrame>(&f.frame);
                 a && a->command == stream_command_byte() && a->status == wire::kStatusSensorFault) {
        fail(fmt::format("the stream ended after {} slots: {}", slots_, status_text(a->status)));
      }
      return;
    case StreamPhase::stopping:
      if (const auto* a = std::get_if<wire::AckFrame>(&f.frame); a && a->command == stream_command_byte()) {
        after_stop(now);
      }
      return;  // frames after the last slot are not recorded
    case StreamPhase::restoring:
      if (const auto* a = std::get_if<wire::AckFrame>(&f.frame); a && a->command == wire::kCommandBaud) {
        if (a->status != wire::kStatusOk)
          host_.note(
              fmt::format("the device refused the switch back to {} baud ({}); it falls back by itself "
                          "within {} s",
                          wire::kBaudDefault, status_text(a->status), wire::kBaudFallbackMs / 1000));
        back_to_default();
        finish(StreamOutcome::completed, {});
      }
      return;
    case StreamPhase::finished:
      return;
  }
}

template <typename Sample>
bool StreamSession::put(const Sample& s) {
  if (auto ok = host_.write(s); !ok) {
    fail(ok.error().message);
    return false;
  }
  ++slots_;
  if (s.lost) ++lost_;
  return true;
}

void StreamSession::take(const wire::RateFrame& r, Time now) {
  last_frame_ = now;
  deadline_ = now + config_.silence_limit;
  for (const RateSample& s : assembler_->add(r)) {
    if (s.seq >= target_) break;
    if (!put(s)) return;
  }
  after_slots(now);
}

void StreamSession::take(const wire::ImuFrame& m, Time now) {
  last_frame_ = now;
  deadline_ = now + config_.silence_limit;
  for (const ImuSample& s : imu_assembler_->add(m)) {
    if (s.seq >= target_) break;
    if (!put(s)) return;
  }
  after_slots(now);
}

void StreamSession::after_slots(Time now) {
  if (slots_ >= target_) {
    phase_ = StreamPhase::stopping;
    keepalive_at_.reset();
    send_stream_command(0, now);
  } else if (fast_ && slots_ >= keepalive_slot_) {
    send_keepalive(now);
  }
}

void StreamSession::send_confirm(Time now) {
  ++confirm_sent_;
  const std::uint8_t b = wire::kCommandTemperature;
  host_.send(std::span<const std::uint8_t>(&b, 1));
  deadline_ = now + config_.command_timeout;
}

void StreamSession::begin_and_start(Time now) {
  const wire::IdentityFrame& id = identity_;
  StreamStart s;
  s.interval_us = config_.interval_us;
  s.lsb_per_dps = static_cast<double>(wire::sensitivity_x10(id.fs_sel)) / 10.0;
  s.identity = id;
  s.channels = config_.channels;
  s.switched_baud = fast_ ? config_.stream_baud : 0;
  if (config_.imu()) {
    imu_assembler_.emplace(config_.interval_us);
  } else {
    assembler_.emplace(config_.interval_us, s.lsb_per_dps);
  }
  if (auto ok = host_.begin(s); !ok) {
    fail(ok.error().message);
    return;
  }
  begun_ = true;
  host_.note(fmt::format("firmware {}.{}.{}, FS_SEL {} ({} LSB per deg/s): streaming {} every {} us for {} s",
                         id.fw_major, id.fw_minor, id.fw_patch, id.fs_sel, s.lsb_per_dps,
                         config_.channels.list(), config_.interval_us, config_.seconds));
  phase_ = StreamPhase::starting;
  send_stream_command(config_.interval_us, now);
}

void StreamSession::after_stop(Time now) {
  if (!fast_) {
    finish(StreamOutcome::completed, {});
    return;
  }
  phase_ = StreamPhase::restoring;
  send_baud(wire::kBaudDefault, now);
}

void StreamSession::back_to_default() {
  fast_ = false;
  port_fast_ = false;
  if (auto ok = host_.set_baud(wire::kBaudDefault); !ok)
    host_.note(
        fmt::format("cannot put the port back at {} baud: {}", wire::kBaudDefault, ok.error().message));
}

void StreamSession::fail_back_to_default(std::string message) {
  fast_ = false;
  port_fast_ = false;
  if (auto ok = host_.set_baud(wire::kBaudDefault); !ok) {
    message += fmt::format("; the port could not be put back at {} baud either: {}", wire::kBaudDefault,
                           ok.error().message);
  } else {
    message += fmt::format("; the port is back at {} baud", wire::kBaudDefault);
  }
  fail(std::move(message));
}

void StreamSession::on_timer(Time now) {
  if (phase_ == StreamPhase::streaming && fast_ && keepalive_at_ && now >= *keepalive_at_)
    send_keepalive(now);
  if (!deadline_ || now < *deadline_) return;
  switch (phase_) {
    case StreamPhase::identifying:
      if (identify_sent_ >= config_.identify_attempts) {
        fail(fmt::format("no answer to identify after {} tries: is it this project's firmware, at this baud?",
                         identify_sent_));
        return;
      }
      send_identify(now);
      return;
    case StreamPhase::switching:
      fail(fmt::format(
          "no acknowledgement of the switch to {} baud within {} ms (firmware without the B "
          "command?): the port stays at {} baud (a device that switched anyway falls back by itself "
          "within {} s); record without --stream-baud",
          config_.stream_baud,
          std::chrono::duration_cast<std::chrono::milliseconds>(config_.command_timeout).count(),
          wire::kBaudDefault, wire::kBaudFallbackMs / 1000));
      return;
    case StreamPhase::confirming:
      if (confirm_sent_ < config_.confirm_attempts) {
        send_confirm(now);
        return;
      }
      fail_back_to_default(
          fmt::format("the device acknowledged the switch to {} baud but did not answer at that speed ({} "
                      "tries): does the "
                      "USB adapter take {} baud? The device falls back by itself within {} s",
                      config_.stream_baud, confirm_sent_, config_.stream_baud, wire::kBaudFallbackMs / 1000));
      return;
    case StreamPhase::starting:
      fail(config_.imu()
               ? "the device did not answer the IMU stream command (firmware without 'M'? record gz "
                 "alone with the rate stream)"
               : "the device did not answer the rate stream command (firmware without a rate stream?)");
      return;
    case StreamPhase::streaming:
      fail(fmt::format("the device stopped streaming: no {} frame for {} ms after {} slots",
                       config_.imu() ? "IMU" : "rate",
                       std::chrono::duration_cast<std::chrono::milliseconds>(config_.silence_limit).count(),
                       slots_));
      return;
    case StreamPhase::stopping:
      host_.note("the device did not acknowledge the end of the stream; the recording is complete anyway");
      after_stop(now);
      return;
    case StreamPhase::restoring:
      host_.note(
          fmt::format("the device did not acknowledge the switch back to {} baud; it falls back by itself "
                      "within {} s",
                      wire::kBaudDefault, wire::kBaudFallbackMs / 1000));
      back_to_default();
      finish(StreamOutcome::completed, {});
      return;
    case StreamPhase::finished:
      return;
  }
}

void StreamSession::stop(std::string_view reason, Time now) {
  if (phase_ == StreamPhase::finished) return;
  if (phase_ == StreamPhase::streaming || phase_ == StreamPhase::starting) send_stream_command(0, now);
  finish(StreamOutcome::stopped, fmt::format("stopped ({}) after {} of {} slots", reason, slots_, target_));
}

void StreamSession::fail(std::string message) { finish(StreamOutcome::failed, std::move(message)); }

void StreamSession::finish(StreamOutcome outcome, std::string message) {
  const bool was_streaming = phase_ == StreamPhase::streaming || phase_ == StreamPhase::starting;
  phase_ = StreamPhase::finished;
  outcome_ = outcome;
  message_ = std::move(message);
  deadline_.reset();
  keepalive_at_.reset();
  if (outcome == StreamOutcome::failed && was_streaming) {
    // Leave the device quiet for whoever opens the port next (interval 0
    // of either command stops whichever stream runs).
    std::uint8_t cmd[wire::kStreamCommandSize];
    wire::encode_stream_command(0, cmd);
    host_.send(cmd);
  }
  if (port_fast_) {
    // Failed or stopped at the fast baud: ask the device back to 115200 now
    // rather than leave the next program 3 s of garbage (not waited for).
    std::uint8_t cmd[wire::kBaudCommandSize];
    wire::encode_baud_command(wire::kBaudDefault, cmd);
    host_.send(cmd);
  }
  if (begun_) {
    if (auto ok = host_.end(outcome == StreamOutcome::completed, message_);
        !ok && outcome_ == StreamOutcome::completed) {
      outcome_ = StreamOutcome::failed;
      message_ = ok.error().message;
    }
  }
}

std::optional<Time> StreamSession::next_deadline() const {
  if (phase_ == StreamPhase::streaming && fast_ && keepalive_at_ &&
      (!deadline_ || *keepalive_at_ < *deadline_))
    return keepalive_at_;
  return deadline_;
}

StreamStats StreamSession::stats() const {
  StreamStats s;
  s.slots = slots_;
  s.target = target_;
  s.lost = lost_;
  if (assembler_) {
    s.received = assembler_->received();
    s.stale = assembler_->stale();
  }
  if (imu_assembler_) {
    s.received = imu_assembler_->received();
    s.stale = imu_assembler_->stale();
  }
  s.keepalives = keepalives_;
  s.decoder = decoder_.stats();
  return s;
}

}  // namespace gyro::capture
