#include "session.h"

#include <fmt/format.h>

#include <algorithm>

#include "gyro/imu_log.h"
#include "stillness.h"

namespace gyro::capture {
namespace {

constexpr int kMaxCalibrateAttempts = 3;
constexpr int kMaxBusyRetries = 50;
constexpr Duration kBusyRetry = std::chrono::milliseconds(200);
constexpr Duration kCalibrationMargin = std::chrono::seconds(2);
constexpr int kMaxRestarts = 3;                        // device restarts tolerated in one run
constexpr std::size_t kMaxScheduleSamples = 1u << 20;  // schedule errors kept for the percentiles
// The run's die temperatures: "unknown" until the T after the run, room for
// "-40.00".."85.00" (the part's range) and more.
constexpr std::size_t kTempWidth = 8;
constexpr std::string_view kTempUnknown = "unknown";

std::string temp_text(std::int16_t raw) {
  if (raw == wire::kTempNotRead) return std::string(kTempUnknown);
  return fmt::format("{:.2f}", gyro::temp_c(raw));
}

std::string status_name(std::uint8_t status) {
  switch (status) {
    case wire::kStatusOk:
      return "ok";
    case wire::kStatusUnknownCommand:
      return "unknown command";
    case wire::kStatusBadCrc:
      return "bad CRC";
    case wire::kStatusTruncated:
      return "command cut short";
    case wire::kStatusOutOfRange:
      return "parameter out of range";
    case wire::kStatusBusy:
      return "busy";
    case wire::kStatusSensorFault:
      return "sensor fault";
    default:
      return fmt::format("status {}", status);
  }
}

}  // namespace

std::string_view phase_name(Phase phase) noexcept {
  switch (phase) {
    case Phase::idle:
      return "idle";
    case Phase::identifying:
      return "identifying";
    case Phase::calibrate_ack:
      return "calibrate-ack";
    case Phase::calibrating:
      return "calibrating";
    case Phase::busy_wait:
      return "busy-wait";
    case Phase::prompting:
      return "prompting";
    case Phase::polling:
      return "polling";
    case Phase::temperature:
      return "temperature";
    case Phase::disconnected:
      return "disconnected";
    case Phase::finished:
      return "finished";
  }
  return "unknown";
}

Session::Session(SessionConfig config, SessionHost& host)
    : config_(std::move(config)),
      host_(host),
      decoder_(config_.header_byte),
      window_({.live = config_.flush_before_request,
               .max_consecutive_timeouts = config_.max_consecutive_timeouts}) {
  runs_ = campaign_runs(config_);
  stats_.runs_total = static_cast<int>(runs_.size());
}

SessionStats Session::stats() const {
  SessionStats s = stats_;
  const gyro::PollCounts& w = window_.counts();
  s.timeouts = w.timeouts;
  s.invalid_replies = w.invalid_replies;
  s.stale_replies = w.stale_replies;
  s.out_of_step = w.out_of_step;
  s.consecutive_timeouts = w.consecutive_timeouts;
  s.decoder = decoder_.counts();
  if (schedule_) s.skipped_slots = schedule_->skipped() + stats_.skipped_slots;
  return s;
}

void Session::start(Time now) {
  if (phase_ != Phase::idle) return;
  if (auto ok = validate(config_); !ok) {
    fail(ok.error().message);
    return;
  }
  if (config_.paper_firmware) {
    extended_ = false;
    host_.note(
        "the paper's firmware reports no calibration stillness: no calibration is checked for motion "
        "(--max-stillness-sd-dps does not apply); keep the sensor still while it calibrates");
    next_run(now);
  } else {
    attempts_ = 0;
    send_identify(now);
  }
}

void Session::send_identify(Time now) {
  if (config_.flush_before_request) {
    count_stale_bytes(host_.flush_input());
    decoder_.reset();
  }
  const std::uint8_t cmd = wire::kCommandIdentify;
  host_.send(std::span<const std::uint8_t>(&cmd, 1));
  ++attempts_;
  phase_ = Phase::identifying;
  phase_deadline_ = now + config_.command_timeout;
}

void Session::next_run(Time now) {
  ++stats_.run_index;
  if (stats_.run_index >= static_cast<int>(runs_.size())) {
    phase_ = Phase::finished;
    outcome_ = Outcome::completed;
    return;
  }
  const auto [n, r] = runs_[static_cast<std::size_t>(stats_.run_index)];
  stats_.samples = n;
  stats_.round = r;
  stats_.run_readings = 0;
  calibration_.reset();
  rejections_ = 0;
  rejected_sd_dps_.clear();
  over_limit_replayed_ = false;
  if (config_.paper_firmware) {
    phase_ = Phase::prompting;
    host_.prompt(fmt::format(
        "run {}/{}: reset the board (its firmware must use N = {}), keep the sensor still, then confirm "
        "(round {})",
        stats_.run_index + 1, runs_.size(), n, r));
    return;
  }
  attempts_ = 0;
  send_calibrate(now);
}

void Session::send_calibrate(Time now) {
  if (config_.flush_before_request) {
    count_stale_bytes(host_.flush_input());
    decoder_.reset();
  }
  std::uint8_t cmd[wire::kCalibrateCommandSize];
  wire::encode_calibrate_command(static_cast<std::uint16_t>(stats_.samples), config_.calibration_interval_us,
                                 cmd);
  host_.send(cmd);
  ++attempts_;
  phase_ = Phase::calibrate_ack;
  phase_deadline_ = now + config_.command_timeout;
  host_.note(fmt::format("N={} round {}: recalibrating ({} samples, {} us apart)", stats_.samples,
                         stats_.round, stats_.samples, config_.calibration_interval_us));
}

void Session::confirm(Time now) {
  if (phase_ != Phase::prompting) return;
  begin_polling(now);
}

std::vector<std::pair<std::string, std::string>> Session::run_metadata() const {
  std::vector<std::pair<std::string, std::string>> m;
  m.emplace_back("interval_ms", format_ms(config_.interval));
  m.emplace_back("frame", extended_ ? "extended" : "paper");
  if (!extended_) {
    m.emplace_back("request_byte", fmt::format("0x{:02X}", config_.request_byte));
    m.emplace_back("header_byte", fmt::format("0x{:02X}", config_.header_byte));
  }
  if (identity_) {
    const auto& id = *identity_;
    m.emplace_back("firmware", fmt::format("gyro-drift {}.{}.{}", id.fw_major, id.fw_minor, id.fw_patch));
    m.emplace_back("who_am_i", fmt::format("0x{:02X}", id.who_am_i));
    m.emplace_back("fs_sel", fmt::format("{}", id.fs_sel));
    m.emplace_back("dlpf_cfg", fmt::format("{}", id.dlpf_cfg));
    m.emplace_back("last_reset", (id.flags & wire::kFlagWatchdogReset) ? "watchdog" : "not the watchdog");
  } else {
    m.emplace_back("firmware", config_.paper_firmware ? "paper (unidentified; N confirmed by the operator)"
                                                      : "unidentified");
  }
  if (calibration_) {
    const auto& c = *calibration_;
    const double n = c.samples > 0 ? static_cast<double>(c.samples) : 1.0;
    const double bias_lsb = static_cast<double>(c.bias_sum) / n;
    const double spread_lsb = static_cast<double>(c.spread_mlsb) * 1e-3;
    m.emplace_back("device_samples", fmt::format("{}", c.samples));  // N the firmware says it used
    m.emplace_back("calibration_interval_us", fmt::format("{}", c.interval_us));
    m.emplace_back("bias_sum_lsb", fmt::format("{}", c.bias_sum));
    m.emplace_back("bias_lsb", fmt::format("{:.6f}", bias_lsb));
    m.emplace_back("stillness_sd_lsb", fmt::format("{:.3f}", spread_lsb));
    if (identity_) {
      const double sens = static_cast<double>(wire::sensitivity_x10(identity_->fs_sel)) / 10.0;
      m.emplace_back("bias_dps", fmt::format("{:.6f}", bias_lsb / sens));
      m.emplace_back("stillness_sd_dps", fmt::format("{:.6f}", spread_lsb / sens));
    }
  }
  if (config_.paper_firmware) {
    m.emplace_back("max_stillness_sd_dps", "unchecked (the paper firmware reports no stillness)");
  } else {
    const auto limit = stillness_limit_dps();
    m.emplace_back("max_stillness_sd_dps", limit ? fmt::format("{:.6f}", *limit) : std::string("off"));
    m.emplace_back("calibration_rejections", fmt::format("{}", rejections_));
    if (over_limit_replayed_) m.emplace_back("stillness_check", "over the limit, replayed as recorded");
  }
  return m;
}

std::optional<double> Session::stillness_limit_dps() const {
  if (config_.paper_firmware || !identity_) return std::nullopt;
  const double limit =
      config_.max_stillness_sd_dps.value_or(default_max_stillness_sd_dps(identity_->dlpf_cfg));
  if (limit == 0.0) return std::nullopt;  // --max-stillness-sd-dps 0: no check
  return limit;
}

bool Session::reject_unsteady_calibration(const wire::CalibrationFrame& cal, Time now) {
  const auto limit = stillness_limit_dps();
  if (!limit) return false;
  const double sd = stillness_sd_dps(cal, identity_->fs_sel);
  if (sd <= *limit) return false;
  ++stats_.calibrations_rejected;
  ++rejections_;
  rejected_sd_dps_.push_back(sd);
  // (A replay never fails here: what the recording does next tells.)
  if (rejections_ > config_.calibration_retries && config_.flush_before_request) {
    std::string sds;
    for (double v : rejected_sd_dps_) sds += fmt::format("{}{:.3f}", sds.empty() ? "" : ", ", v);
    fail(
        fmt::format("N={} round {}: the sensor never held still: {} calibration{} in a row had a "
                    "stillness sd above {:.3f} deg/s ({} deg/s); keep the sensor still while it calibrates, "
                    "or raise --max-stillness-sd-dps (0: no check)",
                    stats_.samples, stats_.round, rejections_, rejections_ == 1 ? "" : "s", *limit, sds));
    return true;
  }
  host_.note(
      fmt::format("N={} round {}: calibration rejected: stillness sd {:.3f} deg/s is above {:.3f} "
                  "deg/s (the sensor moved); retry {} of {}",
                  stats_.samples, stats_.round, sd, *limit, rejections_, config_.calibration_retries));
  attempts_ = 0;
  send_calibrate(now);
  return true;
}

void Session::begin_polling(Time now) {
  RunStart run;
  run.samples = stats_.samples;
  run.round = stats_.round;
  run.extended = extended_;
  run.metadata = run_metadata();
  if (!config_.paper_firmware && config_.flush_before_request) {  // live, our firmware
    run.reserved.push_back({"temp_c_start", std::string(kTempUnknown), kTempWidth});
    run.reserved.push_back({"temp_c_end", std::string(kTempUnknown), kTempWidth});
  }
  if (auto ok = host_.begin_run(run); !ok) {
    fail(ok.error().message);
    return;
  }
  run_open_ = true;
  stats_.run_readings = 0;
  if (schedule_) stats_.skipped_slots += schedule_->skipped();
  // Slot 0 is when the run really starts: opening its log (begin_run) may
  // have taken a while since `now`, and a schedule anchored before that
  // would leave every later request early against the first one.
  now = std::max(now, host_.clock().value_or(now));
  schedule_.emplace(now, config_.interval);
  phase_ = Phase::polling;
  quiet_at_.reset();
  window_.begin_run(extended_);
  send_poll(now);
}

void Session::send_poll(Time now) {
  if (window_.is_open()) close_window(now);
  if (phase_ != Phase::polling) return;
  if (paused_) {
    ++stats_.paused_slots;
    schedule_->advance(now);
    return;
  }
  if (config_.flush_before_request) {
    count_stale_bytes(host_.flush_input());
    decoder_.reset();
  }
  quiet_at_.reset();
  const std::uint8_t req = extended_ ? wire::kRequestExtended : config_.request_byte;
  // When the request really leaves: closing the previous window (a row
  // written to disk) may have taken a while since `now`.
  const Time sent = std::max(now, host_.clock().value_or(now));
  if (window_.open(sent) == gyro::PollSlot::probe) {
    schedule_->advance(sent);
    // Listen for the whole slot: a late reply may come any time before the
    // next request (which closes this window first).
    window_end_ =
        std::max(sent + config_.reply_timeout, schedule_->deadline() - std::chrono::microseconds(100));
    return;
  }
  if (schedule_errors_ns_.size() < kMaxScheduleSamples) {
    schedule_errors_ns_.push_back((sent - schedule_->deadline()).count());
  }
  host_.send(std::span<const std::uint8_t>(&req, 1));
  ++stats_.requests;
  window_end_ = sent + config_.reply_timeout;
  schedule_->advance(sent);
  if (!backlog_.empty()) {
    std::vector<Frame> backlog;
    backlog.swap(backlog_);
    frames_.insert(frames_.begin(), backlog.begin(), backlog.end());
    handle_frames(now);
  }
}

void Session::close_window(Time now) {
  // The line has been quiet until the window's end: a paper frame that ends
  // the buffered bytes is confirmed by that silence.
  decoder_.end_of_burst(frames_);
  handle_frames(now);
  if (!window_.is_open() || phase_ != Phase::polling) return;
  quiet_at_.reset();
  handle_poll_outcome(window_.close(), now);
}

void Session::on_bytes(std::span<const std::uint8_t> bytes, Time now) {
  if (bytes.empty()) return;
  const bool listening = phase_ == Phase::identifying || phase_ == Phase::calibrate_ack ||
                         phase_ == Phase::calibrating || phase_ == Phase::temperature ||
                         (phase_ == Phase::polling && window_.is_open());
  if (!listening) {
    count_stale_bytes(bytes.size());
    return;
  }
  decoder_.feed(bytes, frames_);
  handle_frames(now);
  if (phase_ == Phase::polling && window_.is_open()) quiet_at_ = now + config_.quiet_gap;
}

void Session::handle_frames(Time now) {
  if (frames_.empty()) return;
  std::vector<Frame> frames;
  frames.swap(frames_);
  for (const Frame& frame : frames) {
    if (phase_ == Phase::finished) return;
    handle_frame(frame, now);
  }
}

void Session::handle_frame(const Frame& frame, Time now) {
  const bool replay = !config_.flush_before_request;
  // A continuous stream (replay): a reply decoded before its request was
  // sent (the decoder confirms paper frames by the ones after them) is kept
  // for that request.
  const bool poll_frame = extended_ ? std::holds_alternative<wire::ExtendedFrame>(frame)
                                    : std::holds_alternative<wire::PaperFrame>(frame);
  if (replay && poll_frame &&
      (phase_ == Phase::prompting || (phase_ == Phase::polling && !window_.is_open()))) {
    backlog_.push_back(frame);
    return;
  }
  // A recording's answers to the 'T' after each run: not replayed.
  if (replay && std::holds_alternative<wire::TemperatureFrame>(frame)) return;
  switch (phase_) {
    case Phase::identifying:
      if (const auto* id = std::get_if<wire::IdentityFrame>(&frame)) {
        identity_ = *id;
        extended_ = config_.frame != FrameChoice::paper;
        host_.note(
            fmt::format("device: gyro-drift firmware {}.{}.{}, WHO_AM_I 0x{:02X}, N={}, fs_sel {}, "
                        "dlpf {}; polling with the {} frame",
                        id->fw_major, id->fw_minor, id->fw_patch, id->who_am_i, id->samples, id->fs_sel,
                        id->dlpf_cfg, extended_ ? "extended" : "paper"));
        if (id->flags & wire::kFlagWatchdogReset) {
          host_.note("device: its last reset was a watchdog reset (the firmware hung for about 1 s)");
        }
        if (id->flags & wire::kFlagSensorFault) {
          fail("the device reports a sensor fault (MPU6050 missing or not answering on I2C)");
          return;
        }
        next_run(now);
      } else {
        ++stats_.unexpected_frames;
      }
      return;
    case Phase::calibrate_ack:
      if (const auto* ack = std::get_if<wire::AckFrame>(&frame);
          ack && ack->command == wire::kCommandCalibrate) {
        if (ack->status == wire::kStatusOk) {
          phase_ = Phase::calibrating;
          const auto wait = std::chrono::microseconds(static_cast<std::int64_t>(stats_.samples) *
                                                      config_.calibration_interval_us * 3 / 2);
          phase_deadline_ = now + wait + kCalibrationMargin;
        } else if (ack->status == wire::kStatusBusy && attempts_ < kMaxBusyRetries) {
          phase_ = Phase::busy_wait;
          phase_deadline_ = now + kBusyRetry;
        } else {
          fail(fmt::format("N={} round {}: the device refused to recalibrate: {}", stats_.samples,
                           stats_.round, status_name(ack->status)));
        }
      } else if (std::holds_alternative<wire::CalibrationFrame>(frame)) {
        // The ack was lost on the line; the report says it all.
        phase_ = Phase::calibrating;
        handle_frame(frame, now);
      } else if (replay && poll_frame && rejections_ > 0 && calibration_) {
        // A recording made without this check (or a looser limit) went on
        // polling with the calibration just rejected: replay it as recorded.
        --rejections_;
        --stats_.calibrations_rejected;
        over_limit_replayed_ = true;
        host_.note(
            fmt::format("N={} round {}: the recording polls after that calibration (it was made "
                        "without the stillness check, or a looser --max-stillness-sd-dps): replayed "
                        "as recorded",
                        stats_.samples, stats_.round));
        begin_polling(now);
        if (phase_ == Phase::polling) handle_frame(frame, now);
      } else {
        ++stats_.unexpected_frames;
      }
      return;
    case Phase::calibrating:
      if (const auto* cal = std::get_if<wire::CalibrationFrame>(&frame)) {
        if (cal->status != wire::kStatusOk) {
          fail(fmt::format("N={} round {}: calibration failed: {}", stats_.samples, stats_.round,
                           status_name(cal->status)));
          return;
        }
        if (cal->samples != stats_.samples) {
          fail(fmt::format("N={} round {}: the device calibrated with N={}", stats_.samples, stats_.round,
                           cal->samples));
          return;
        }
        calibration_ = *cal;
        host_.note(fmt::format("N={} round {}: calibrated, bias {:.3f} LSB, stillness sd {:.3f} LSB",
                               stats_.samples, stats_.round,
                               static_cast<double>(cal->bias_sum) / static_cast<double>(cal->samples),
                               static_cast<double>(cal->spread_mlsb) * 1e-3));
        if (reject_unsteady_calibration(*cal, now)) return;
        begin_polling(now);
      } else {
        ++stats_.unexpected_frames;
      }
      return;
    case Phase::polling: {
      const auto* ack = std::get_if<wire::AckFrame>(&frame);
      if (replay && ((ack && ack->command == wire::kCommandCalibrate) ||
                     std::holds_alternative<wire::CalibrationFrame>(frame))) {
        // The recording moves on to the next calibration. The replies
        // decoded ahead are this run's: take them first, each at its slot.
        while (!backlog_.empty() && phase_ == Phase::polling) send_poll(std::max(now, schedule_->deadline()));
        if (phase_ != Phase::polling) {  // they completed the run
          if (phase_ == Phase::calibrate_ack) handle_frame(frame, now);
          return;
        }
        // Else this run ends here, short; the frame starts the next run.
        finish_run(false,
                   fmt::format("the recorded stream moves on to the next run after {} readings",
                               stats_.run_readings),
                   now);
        if (phase_ == Phase::finished) return;
        next_run(now);
        if (phase_ == Phase::calibrate_ack) handle_frame(frame, now);
        return;
      }
      handle_poll_reply(frame, now);
      return;
    }
    case Phase::temperature:
      if (const auto* t = std::get_if<wire::TemperatureFrame>(&frame)) {
        complete_run(t, now);
      } else if (const auto* ack = std::get_if<wire::AckFrame>(&frame);
                 ack && ack->command == wire::kCommandTemperature) {
        temperature_unsupported_ = true;
        host_.note(
            "the firmware does not know 'T' (the die temperature): the logs' temp_c_start and "
            "temp_c_end stay unknown");
        complete_run(nullptr, now);
      } else {
        ++stats_.unexpected_frames;  // a late poll reply
      }
      return;
    default:
      ++stats_.unexpected_frames;
      return;
  }
}

void Session::handle_poll_reply(const Frame& frame, Time now) {
  const gyro::PollOutcome out = window_.on_reply(frame);
  if (!window_.is_open()) quiet_at_.reset();
  handle_poll_outcome(out, now);
}

void Session::handle_poll_outcome(const gyro::PollOutcome& out, Time now) {
  switch (out.event) {
    case gyro::PollEvent::reading:
      write_reading(out.reading, now);
      return;
    case gyro::PollEvent::not_a_reply:
      ++stats_.unexpected_frames;
      return;
    case gyro::PollEvent::stale:
    case gyro::PollEvent::held:
    case gyro::PollEvent::invalid:
    case gyro::PollEvent::probe_next:
    case gyro::PollEvent::timeout:
    case gyro::PollEvent::probe_quiet:
      return;
    case gyro::PollEvent::device_restarted:
    case gyro::PollEvent::sensor_fault:
    case gyro::PollEvent::replies_late:
    case gyro::PollEvent::out_of_step:
      // replies_late: how late is not known, so no row of this attempt can
      // be trusted to its time; the campaign gives up after kMaxRestarts with
      // the reason (and the adapter hint, live.cpp).
      device_restarted(out.reason, now);
      return;
    case gyro::PollEvent::stopped_answering:
      fail(fmt::format("N={} round {}: {}", stats_.samples, stats_.round, out.reason));
      return;
  }
}

void Session::write_reading(const Reading& reading, Time now) {
  if (auto ok = host_.write_reading(reading); !ok) {
    fail(ok.error().message);
    return;
  }
  ++stats_.run_readings;
  ++stats_.readings;
  stats_.last_t_s = reading.t_s;
  stats_.last_yaw_deg = reading.yaw_deg;
  if (stats_.run_readings >= static_cast<std::uint64_t>(config_.readings)) run_readings_done(now);
}

void Session::run_readings_done(Time now) {
  const bool live = config_.flush_before_request;
  if (config_.paper_firmware || !live || temperature_unsupported_) {
    complete_run(nullptr, now);
    return;
  }
  window_.abandon();
  quiet_at_.reset();
  count_stale_bytes(host_.flush_input());
  decoder_.reset();
  const std::uint8_t cmd = wire::kCommandTemperature;
  host_.send(std::span<const std::uint8_t>(&cmd, 1));
  phase_ = Phase::temperature;
  phase_deadline_ = now + config_.command_timeout;
}

void Session::complete_run(const wire::TemperatureFrame* t, Time now) {
  if (t && run_open_) {
    // cal_temp_raw: read with the last sample of this run's calibration,
    // where its t_s 0 is; temp_raw: now, after its last reading.
    for (const auto& [key, raw] :
         {std::pair{"temp_c_start", t->cal_temp_raw}, std::pair{"temp_c_end", t->temp_raw}}) {
      if (auto ok = host_.fill_run_metadata(key, temp_text(raw)); !ok) {
        fail(ok.error().message);
        return;
      }
    }
  }
  finish_run(true, {}, now);
  if (phase_ == Phase::finished) return;
  next_run(now);
}

void Session::count_stale_bytes(std::size_t count) {
  stats_.stale_bytes += count;
  window_.on_stale_bytes(count);
}

void Session::device_restarted(std::string reason, Time now) {
  const bool replay = !config_.flush_before_request;
  finish_run(false, reason, now);
  if (phase_ == Phase::finished) return;
  if (replay) {
    // A recording: the restart is where the next run begins.
    next_run(now);
    return;
  }
  ++restarts_;
  if (restarts_ > kMaxRestarts) {
    fail(fmt::format("N={} round {}: {} restarts of the device in this run; giving up", stats_.samples,
                     stats_.round, restarts_ - 1));
    return;
  }
  host_.note(fmt::format("N={} round {}: {}; the run starts again (the readings so far stay in the .partial)",
                         stats_.samples, stats_.round, reason));
  --stats_.run_index;  // the same run again, from its calibration
  next_run(now);
}

void Session::finish_run(bool completed, std::string reason, Time /*now*/) {
  window_.abandon();
  quiet_at_.reset();
  if (!run_open_) return;
  run_open_ = false;
  if (auto ok = host_.end_run(completed, reason); !ok) {
    fail(ok.error().message);
    return;
  }
  if (completed) {
    ++stats_.runs_done;
    restarts_ = 0;
    host_.note(fmt::format("N={} round {}: complete, {} readings, {} timeouts so far", stats_.samples,
                           stats_.round, stats_.run_readings, window_.counts().timeouts));
  }
}

void Session::fail(std::string message) {
  if (phase_ == Phase::finished) return;
  phase_ = Phase::finished;
  outcome_ = Outcome::failed;
  message_ = std::move(message);
  if (run_open_) {
    run_open_ = false;
    (void)host_.end_run(false, message_);
  }
  window_.abandon();
  quiet_at_.reset();
}

void Session::stop(std::string_view reason) {
  if (phase_ == Phase::finished) return;
  // Waiting for the temperature, the run has all its readings: complete.
  finish_run(phase_ == Phase::temperature, std::string(reason), Time{});
  if (phase_ == Phase::finished) return;  // closing failed
  phase_ = Phase::finished;
  outcome_ = Outcome::stopped;
  message_ = std::string(reason);
}

void Session::link_lost(std::string_view reason) {
  if (phase_ == Phase::finished || phase_ == Phase::disconnected || phase_ == Phase::idle) return;
  // Waiting for the temperature, the run has all its readings: complete, and
  // the campaign goes on with the next run when the port is back.
  run_done_at_link_lost_ = phase_ == Phase::temperature;
  finish_run(run_done_at_link_lost_, std::string(reason), Time{});
  if (phase_ == Phase::finished) return;
  ++stats_.disconnects;
  window_.abandon();
  quiet_at_.reset();
  backlog_.clear();
  phase_ = Phase::disconnected;
}

void Session::link_restored(Time now) {
  if (phase_ != Phase::disconnected) return;
  decoder_.reset();
  host_.note(fmt::format("the port is back; run {} (N={} round {}) starts over", stats_.run_index + 1,
                         stats_.samples, stats_.round));
  // The interrupted run (or the one about to start) is done again from its
  // calibration; a board that was reset or replugged is identified anew.
  if (stats_.run_index >= 0 && !run_done_at_link_lost_) --stats_.run_index;
  run_done_at_link_lost_ = false;
  if (config_.paper_firmware) {
    next_run(now);
  } else {
    attempts_ = 0;
    send_identify(now);
  }
}

void Session::on_end_of_stream(Time now) {
  if (phase_ == Phase::finished) return;
  decoder_.end_of_burst(frames_);
  handle_frames(now);
  if (phase_ == Phase::finished) return;
  // Replies decoded ahead of their requests are still to be taken: the
  // driver goes on (the next request takes the next one) and calls again.
  if (!backlog_.empty() && !awaiting_bytes()) return;
  stop("the byte stream ended before the campaign did");
}

std::optional<Duration> Session::schedule_error(double p) const {
  if (schedule_errors_ns_.empty() || !(p >= 0.0 && p <= 1.0)) return std::nullopt;
  std::vector<std::int64_t> v = schedule_errors_ns_;
  for (auto& e : v) e = e < 0 ? -e : e;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return Duration{v[k]};
}

std::optional<Time> Session::next_deadline() const {
  switch (phase_) {
    case Phase::identifying:
    case Phase::calibrate_ack:
    case Phase::calibrating:
    case Phase::busy_wait:
    case Phase::temperature:
      return phase_deadline_;
    case Phase::polling: {
      Time t = schedule_->deadline();
      if (window_.is_open()) t = std::min(t, window_end_);
      if (quiet_at_) t = std::min(t, *quiet_at_);
      return t;
    }
    default:
      return std::nullopt;
  }
}

bool Session::awaiting_bytes() const noexcept {
  return phase_ == Phase::identifying || phase_ == Phase::calibrate_ack || phase_ == Phase::calibrating ||
         phase_ == Phase::temperature || (phase_ == Phase::polling && window_.is_open());
}

void Session::on_timer(Time now) {
  switch (phase_) {
    case Phase::identifying:
      if (now < phase_deadline_) return;
      if (attempts_ < config_.identify_attempts) {
        send_identify(now);
      } else {
        fail(fmt::format(
            "no answer to identify after {} attempts: is the device running the gyro-drift firmware "
            "(for the paper's firmware use --paper-firmware)?",
            attempts_));
      }
      return;
    case Phase::calibrate_ack:
      if (now < phase_deadline_) return;
      if (attempts_ < kMaxCalibrateAttempts) {
        send_calibrate(now);
      } else {
        fail(fmt::format("N={} round {}: no answer to the recalibrate command after {} attempts",
                         stats_.samples, stats_.round, attempts_));
      }
      return;
    case Phase::calibrating:
      if (now < phase_deadline_) return;
      fail(fmt::format("N={} round {}: the device did not report the end of its calibration in time",
                       stats_.samples, stats_.round));
      return;
    case Phase::busy_wait:
      if (now < phase_deadline_) return;
      send_calibrate(now);
      return;
    case Phase::temperature:
      if (now < phase_deadline_) return;
      host_.note(
          fmt::format("N={} round {}: no answer to 'T' (the die temperature): temp_c_start and "
                      "temp_c_end stay unknown",
                      stats_.samples, stats_.round));
      complete_run(nullptr, now);
      return;
    case Phase::polling:
      if (quiet_at_ && now >= *quiet_at_) {
        quiet_at_.reset();
        decoder_.end_of_burst(frames_);
        handle_frames(now);
        if (phase_ != Phase::polling) return;
      }
      if (window_.is_open() && now >= window_end_) {
        close_window(now);
        if (phase_ != Phase::polling) return;
      }
      if (now >= schedule_->deadline()) send_poll(now);
      return;
    default:
      return;
  }
}

}  // namespace gyro::capture
