#include "gyro/poll_window.h"

#include <fmt/format.h>

#include <cmath>
#include <utility>

namespace gyro {
namespace {

double seconds(std::chrono::nanoseconds d) { return static_cast<double>(d.count()) * 1e-9; }

PollOutcome event(PollEvent e, std::string reason = {}) {
  PollOutcome out;
  out.event = e;
  out.reason = std::move(reason);
  return out;
}

}  // namespace

PollWindow::PollWindow(PollWindowConfig config) noexcept : config_(config) {}

void PollWindow::begin_run(bool extended) noexcept {
  extended_ = extended;
  open_ = false;
  held_.reset();
  // The run's first extended reply teaches the seq (a device that restarted
  // since the last run counts from 0 again).
  expected_seq_.reset();
  unanchored_timeouts_ = 0;
  probe_next_ = false;
  probe_window_ = false;
  stale_since_probe_ = false;
  stale_lag_.reset();
  stale_mixed_ = false;
  streak_lag_.reset();
  out_of_step_streak_ = 0;
  counts_.consecutive_timeouts = 0;
  run_readings_ = 0;
  have_first_ = false;
  last_t_us_ = 0;
  dev_us_ = 0;
}

PollSlot PollWindow::open(std::chrono::nanoseconds at) noexcept {
  held_.reset();
  stale_lag_.reset();
  stale_mixed_ = false;
  open_ = true;
  sent_ = at;
  if (probe_next_) {
    // A window with no request: a reply in it answers an earlier request.
    probe_next_ = false;
    probe_window_ = true;
    return PollSlot::probe;
  }
  return PollSlot::request;
}

void PollWindow::abandon() noexcept {
  open_ = false;
  held_.reset();
}

void PollWindow::on_stale_bytes(std::size_t count) noexcept {
  if (count > 0) stale_since_probe_ = true;
}

bool PollWindow::stale_by_seq(const wire::ExtendedFrame& ext) noexcept {
  if (!expected_seq_) return false;
  // Modulo 2^16: 65535 is one before 0, not 65535 after it.
  const auto ahead = static_cast<std::int16_t>(static_cast<std::uint16_t>(ext.seq - *expected_seq_));
  if (ahead >= 0) return false;
  ++counts_.stale_replies;
  const auto lag = static_cast<std::uint16_t>(*expected_seq_ - ext.seq);
  if (!stale_lag_) {
    stale_lag_ = lag;
  } else if (*stale_lag_ != lag) {
    stale_mixed_ = true;
  }
  return true;
}

PollOutcome PollWindow::on_reply(const Frame& frame) {
  if (!open_) return event(PollEvent::not_a_reply);
  if (extended_) {
    const auto* ext = std::get_if<wire::ExtendedFrame>(&frame);
    if (!ext) return event(PollEvent::not_a_reply);
    // A late reply to an earlier request: dropped, the window stays open.
    // (A reply with a restart or fault flag is never a late one of this run:
    // the device was calibrated when it answered the run's requests.)
    const bool alarm =
        (ext->flags & (wire::kFlagSensorFault | wire::kFlagCalibrating | wire::kFlagUncalibrated)) != 0;
    if (!alarm && stale_by_seq(*ext)) return event(PollEvent::stale);
    return take_extended(*ext);
  }
  const auto* paper = std::get_if<wire::PaperFrame>(&frame);
  if (!paper) return event(PollEvent::not_a_reply);
  if (config_.live) {
    // Keep it until the window closes. One request gets one reply, so a
    // second paper frame in the same window means this one was a late reply
    // to an earlier request.
    if (held_) ++counts_.stale_replies;
    held_ = *paper;
    return event(PollEvent::held);
  }
  return take_paper(*paper);
}

PollOutcome PollWindow::close() {
  if (held_) {  // the window's paper reply, kept until now
    const wire::PaperFrame paper = *held_;
    held_.reset();
    return take_paper(paper);
  }
  open_ = false;
  if (probe_window_) {
    probe_window_ = false;
    // Bytes flushed or dropped since the probe was decided are a reply to
    // the request before it: late. Quiet: the reply that taught the seq was
    // on time.
    if (stale_since_probe_) return late();
    return event(PollEvent::probe_quiet);
  }
  ++counts_.timeouts;
  ++counts_.consecutive_timeouts;
  if (!expected_seq_) ++unanchored_timeouts_;
  // The device counted the reply it sent for this request, even if it never
  // arrives here (or arrives late: then its seq is older than the next one).
  if (expected_seq_) expected_seq_ = static_cast<std::uint16_t>(*expected_seq_ + 1u);
  if (stale_lag_ && !stale_mixed_) {
    if (streak_lag_ == stale_lag_) {
      ++out_of_step_streak_;
    } else {
      streak_lag_ = stale_lag_;
      out_of_step_streak_ = 1;
    }
  } else {
    streak_lag_.reset();
    out_of_step_streak_ = 0;
  }
  if (counts_.consecutive_timeouts >= config_.max_consecutive_timeouts) {
    return event(PollEvent::stopped_answering,
                 fmt::format("the device stopped answering ({} requests in a row without a reply)",
                             counts_.consecutive_timeouts));
  }
  if (out_of_step_streak_ >= kOutOfStepWindows) {
    ++counts_.out_of_step;
    const int lag = *streak_lag_;
    out_of_step_streak_ = 0;
    return event(
        PollEvent::out_of_step,
        fmt::format("the device's replies stay {} behind the requests ({} windows in a row with only "
                    "stale replies: a request it never got, or replies slower than the interval)",
                    lag, kOutOfStepWindows));
  }
  return event(PollEvent::timeout);
}

PollOutcome PollWindow::late() {
  // How late is not known (a seq learned now could still be off by the
  // replies in flight), so no row of this attempt can be trusted to its time.
  open_ = false;
  ++counts_.out_of_step;
  return event(PollEvent::replies_late,
               "a reply came in a window with no request: the device's replies arrive later than the reply "
               "window (a USB adapter's latency timer, or a slow link)");
}

PollOutcome PollWindow::take_extended(const wire::ExtendedFrame& ext) {
  const bool anchored = expected_seq_.has_value();
  expected_seq_ = static_cast<std::uint16_t>(ext.seq + 1u);
  if (probe_window_) {
    // A reply where no request was sent: late.
    probe_window_ = false;
    ++counts_.stale_replies;
    return late();
  }
  streak_lag_.reset();
  out_of_step_streak_ = 0;
  open_ = false;
  counts_.consecutive_timeouts = 0;
  if (ext.flags & wire::kFlagSensorFault) {
    ++counts_.invalid_replies;
    // An I2C fault (a sensor that stopped answering or holds SDA low): the
    // run's next attempt recalibrates, and its `C` frees the bus and
    // re-initialises the sensor; a sensor really gone fails that calibration.
    return event(PollEvent::sensor_fault, "the device reports a sensor fault (I2C)");
  }
  if (ext.flags & (wire::kFlagCalibrating | wire::kFlagUncalibrated)) {
    ++counts_.invalid_replies;
    // Calibrating again, or no bias at all, after this run's readings: the
    // device restarted under us.
    if (!have_first_) return event(PollEvent::invalid);
    return event(PollEvent::device_restarted,
                 (ext.flags & wire::kFlagWatchdogReset)
                     ? "the device restarted after a watchdog reset (its firmware hung)"
                     : "the device restarted (calibrating / uncalibrated flag)");
  }
  if (ext.flags & wire::kFlagYawSaturated) {
    ++counts_.invalid_replies;
    return event(PollEvent::invalid);
  }
  if (!anchored && unanchored_timeouts_ > 0 && config_.live) {
    // The run's first reply came after timed-out windows: it may answer an
    // earlier request, and a seq learned from it would then put every row of
    // the run one interval off. Not taken; the next slot sends no request,
    // and whether a reply comes in it tells which.
    probe_next_ = true;
    stale_since_probe_ = false;
    return event(PollEvent::probe_next);
  }
  return reading(static_cast<double>(ext.yaw_udeg) * 1e-6, ext.t_us);
}

PollOutcome PollWindow::take_paper(const wire::PaperFrame& paper) {
  open_ = false;
  counts_.consecutive_timeouts = 0;
  const float yaw = wire::float_from_binary16(paper.yaw_binary16);
  if (!std::isfinite(yaw)) {  // NaN: calibrating; inf: out of binary16's range
    ++counts_.invalid_replies;
    // NaN after this run's readings: the board was reset (it calibrates).
    if (std::isnan(yaw) && have_first_) {
      return event(PollEvent::device_restarted, "the device restarted (NaN replies: calibrating)");
    }
    return event(PollEvent::invalid);
  }
  return reading(static_cast<double>(yaw), std::nullopt);
}

PollOutcome PollWindow::reading(double yaw_deg, std::optional<std::uint32_t> t_us) {
  PollOutcome out;
  out.event = PollEvent::reading;
  PollReading& r = out.reading;
  if (!have_first_) {
    have_first_ = true;
    first_sent_ = sent_;
    if (t_us) last_t_us_ = *t_us;
  }
  if (t_us) {
    dev_us_ += static_cast<std::uint32_t>(*t_us - last_t_us_);  // modular: right across the wrap
    last_t_us_ = *t_us;
    r.t_dev_s = static_cast<double>(dev_us_) * 1e-6;
  }
  r.seq = run_readings_++;
  r.t_s = seconds(sent_ - first_sent_);
  r.yaw_deg = yaw_deg;
  return out;
}

}  // namespace gyro
