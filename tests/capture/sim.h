// sim.h: a fake clock, a fake host and a scriptable fake device, to drive
// gyro::capture::Session in tests without a port or a clock.
//
// The device answers what the session sends (wire.h's encoders), after a
// latency, through a queue of timed deliveries; the loop advances the fake
// clock to the earliest of the session's deadline and the next delivery.
// Knobs make it misbehave: stay silent for some requests, answer late,
// answer twice, answer busy, report another N, send NaN while calibrating.
#pragma once

#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gyro/wire.h"
#include "session.h"

namespace gyro::capture::sim {

using namespace std::chrono_literals;

struct RecordedRun {
  RunStart start;
  std::vector<Reading> readings;
  std::optional<bool> completed;
  std::string reason;
  std::vector<std::pair<std::string, std::string>> filled;  ///< fill_run_metadata, in order
};

/// Records everything the session asks of the host.
class FakeHost : public SessionHost {
 public:
  std::function<void(std::span<const std::uint8_t>)> device;  ///< gets each send
  std::vector<std::pair<Time, std::vector<std::uint8_t>>> sends;
  std::vector<Time> flushes;
  std::vector<RecordedRun> runs;
  std::vector<std::string> notes, prompts;
  Time now{0};
  int fail_write_after = -1;  ///< write_reading fails after this many (disk full)

  std::size_t flush_input() override {
    flushes.push_back(now);
    return 0;
  }
  void send(std::span<const std::uint8_t> bytes) override {
    sends.emplace_back(now, std::vector<std::uint8_t>(bytes.begin(), bytes.end()));
    if (device) device(bytes);
  }
  Result<void> begin_run(const RunStart& run) override {
    runs.push_back(RecordedRun{run, {}, std::nullopt, {}, {}});
    return {};
  }
  Result<void> write_reading(const Reading& r) override {
    if (fail_write_after >= 0 && static_cast<int>(runs.back().readings.size()) >= fail_write_after) {
      return make_error(Errc::io_error, "runs/x.csv.partial: No space left on device");
    }
    runs.back().readings.push_back(r);
    return {};
  }
  Result<void> fill_run_metadata(std::string_view key, std::string_view value) override {
    runs.back().filled.emplace_back(key, value);
    return {};
  }
  Result<void> end_run(bool completed, std::string_view reason) override {
    runs.back().completed = completed;
    runs.back().reason = std::string(reason);
    return {};
  }
  void prompt(std::string_view text) override { prompts.emplace_back(text); }
  void note(std::string_view text) override { notes.emplace_back(text); }

  /// Send times of the poll requests (byte `req`).
  std::vector<Time> poll_times(std::uint8_t req) const {
    std::vector<Time> t;
    for (const auto& [when, bytes] : sends)
      if (bytes.size() == 1 && bytes[0] == req) t.push_back(when);
    return t;
  }
};

/// A device speaking wire.h, with faults.
class FakeDevice {
 public:
  Duration latency = 1ms;        ///< request -> reply
  Duration late_by = 0ms;        ///< extra delay on the replies `late` selects
  std::function<bool(int)> silent = [](int) { return false; };  ///< poll k's reply is lost on the line
  std::function<bool(int)> late = [](int) { return false; };    ///< poll k answered late_by later
  std::function<bool(int)> twice = [](int) { return false; };   ///< poll k answered twice
  /// Poll k never reaches the device (no reply, its seq does not advance).
  std::function<bool(int)> deaf = [](int) { return false; };
  std::uint16_t seq = 0;  ///< seq of the next extended reply (counts replies sent, wraps)
  /// Line fault on poll k's reply: 0 none, 1 a garbage byte before it, 2 one
  /// of its bytes lost, 3 a garbage byte after it.
  std::function<int(int)> corrupt = [](int) { return 0; };
  std::uint8_t garbage = 0xA5;   ///< the garbage byte (a header value: the hard case)
  bool paper_only = false;     ///< ignores everything but the paper request
  int busy_answers = 0;        ///< first recalibrates answered busy
  int report_samples = -1;     ///< CalibrationFrame's N (-1: the one asked)
  int nan_polls = 0;           ///< first polls of each run answered NaN (paper)
  /// The stillness (spread_mlsb) of calibration k (0, 1, ...): 9 LSB, a still
  /// MPU6050 at its DLPF, unless a test makes the sensor move.
  std::function<std::uint32_t(int)> spread_mlsb = [](int) { return 9000u; };
  int calibrations = 0;        ///< calibration reports sent
  /// 'T': answered with a TemperatureFrame (TEMP_OUT at calibration k is
  /// -1700 - k, now -1360 - temperatures), or, when false, as the firmware
  /// before 'T' did (an unknown-command AckFrame); silent when `temp_silent`.
  bool knows_temperature = true;
  bool temp_silent = false;
  int temperatures = 0;  ///< 'T's answered
  std::uint8_t header = wire::kHeaderPaper;
  std::uint8_t identity_flags = 0;  ///< flags of the IdentityFrame
  /// Flags of poll k's extended reply (a sensor fault, a restart).
  std::function<std::uint8_t(int)> extended_flags = [](int) { return std::uint8_t{0}; };
  std::uint32_t t_us = 0xFFFFF000u;  ///< device clock (wraps soon)
  double yaw_deg = 0;          ///< increases 0.01 per poll answered
  int polls = 0;               ///< polls seen
  int polls_this_run = 0;
  std::vector<double> sent_yaw;  ///< every yaw value answered, in order
  std::map<Time, double> yaw_by_request;  ///< the yaw answered to the request sent at that time

  /// Deliveries not yet made: time -> bytes.
  std::multimap<Time, std::vector<std::uint8_t>> pending;

  void on_receive(std::span<const std::uint8_t> bytes, Time now) {
    std::uint8_t f[wire::kMaxFrameSize];
    const std::uint8_t c = bytes[0];
    auto reply = [&](std::size_t n, Duration extra = 0ms) {
      pending.emplace(now + latency + extra, std::vector<std::uint8_t>(f, f + n));
    };
    if (c == wire::kRequestPaper || c == wire::kRequestExtended) {
      const int k = polls++;
      if (deaf(k)) return;
      const int kr = polls_this_run++;
      if (silent(k)) {
        ++seq;  // sent, lost on the line
        return;
      }
      const Duration extra = late(k) ? late_by : 0ms;
      t_us += 15000;
      std::size_t n = 0;
      if (c == wire::kRequestPaper) {
        if (kr < nan_polls) {
          wire::encode(wire::PaperFrame{wire::kBinary16QuietNaN}, f);
        } else {
          yaw_deg += 0.25;
          const std::uint16_t h = wire::binary16_from_float(static_cast<float>(yaw_deg));
          sent_yaw.push_back(static_cast<double>(wire::float_from_binary16(h)));
          yaw_by_request[now] = sent_yaw.back();
          wire::encode(wire::PaperFrame{h}, f);
        }
        f[0] = header;
        n = wire::kPaperFrameSize;
      } else {
        if (paper_only) return;
        yaw_deg += 0.01;
        const auto udeg = static_cast<std::int32_t>(std::lround(yaw_deg * 1e6));
        sent_yaw.push_back(static_cast<double>(udeg) * 1e-6);
        yaw_by_request[now] = sent_yaw.back();
        wire::encode(wire::ExtendedFrame{seq++, t_us, udeg, extended_flags(k)}, f);
        n = wire::kExtendedFrameSize;
      }
      std::vector<std::uint8_t> wire_bytes(f, f + n);
      const std::size_t lost = 1 + static_cast<std::size_t>(k) % (n - 1);
      switch (corrupt(k)) {
        case 1: wire_bytes.insert(wire_bytes.begin(), garbage); break;
        case 2: wire_bytes.erase(wire_bytes.begin() + static_cast<std::ptrdiff_t>(lost)); break;
        case 3: wire_bytes.push_back(garbage); break;
        default: break;
      }
      if (corrupt(k) == 2) sent_yaw.pop_back();  // that value never arrives whole
      pending.emplace(now + latency + extra, wire_bytes);
      if (twice(k)) reply(n, extra + 500us);
      return;
    }
    if (paper_only) return;
    if (c == wire::kCommandTemperature) {
      if (temp_silent) return;
      if (!knows_temperature) {
        wire::encode(wire::AckFrame{c, wire::kStatusUnknownCommand}, f);
        reply(wire::kAckFrameSize);
        return;
      }
      const auto cal = static_cast<std::int16_t>(calibrations > 0 ? -1700 - (calibrations - 1) : wire::kTempNotRead);
      wire::encode(wire::TemperatureFrame{cal, static_cast<std::int16_t>(-1360 - temperatures++),
                                          static_cast<std::uint8_t>(calibrations + 1), 0},
                   f);
      reply(wire::kTemperatureFrameSize);
    } else if (c == wire::kCommandIdentify) {
      wire::encode(wire::IdentityFrame{1, 0, 0, 10, 5000, 0, 1, 0x68, identity_flags}, f);
      reply(wire::kIdentityFrameSize);
    } else if (c == wire::kCommandCalibrate && bytes.size() == wire::kCalibrateCommandSize) {
      const std::uint16_t n = wire::get_u16(bytes.data() + 1);
      if (busy_answers > 0) {
        --busy_answers;
        wire::encode(wire::AckFrame{c, wire::kStatusBusy}, f);
        reply(wire::kAckFrameSize);
        return;
      }
      wire::encode(wire::AckFrame{c, wire::kStatusOk}, f);
      reply(wire::kAckFrameSize);
      const auto reported = static_cast<std::uint16_t>(report_samples >= 0 ? report_samples : n);
      wire::encode(wire::CalibrationFrame{wire::kStatusOk, reported, wire::get_u16(bytes.data() + 3),
                                          static_cast<std::int32_t>(150 * n), spread_mlsb(calibrations++)},
                   f);
      pending.emplace(now + latency + std::chrono::microseconds(5000LL * n), std::vector<std::uint8_t>(f, f + 16));
      polls_this_run = 0;
    }
  }
};

/// Runs the session against the device until it finishes or `limit`.
/// `wake_late` delays every timer wake-up (a busy OS).
inline void run(Session& s, FakeHost& host, FakeDevice& dev, Time limit, Duration wake_late = 0ns) {
  if (!host.device) host.device = [&](std::span<const std::uint8_t> b) { dev.on_receive(b, host.now); };
  s.start(host.now);
  while (s.phase() != Phase::finished && host.now < limit) {
    std::optional<Time> next = s.next_deadline();
    if (next) *next += wake_late;
    const bool delivery_first = !dev.pending.empty() && (!next || dev.pending.begin()->first <= *next);
    if (delivery_first) {
      auto it = dev.pending.begin();
      host.now = std::max(host.now, it->first);
      const auto bytes = it->second;
      dev.pending.erase(it);
      s.on_bytes(bytes, host.now);
    } else if (next) {
      host.now = std::max(host.now, *next);
      s.on_timer(host.now);
    } else if (s.phase() == Phase::prompting) {
      host.now += 1s;
      dev.polls_this_run = 0;  // the operator has reset the board
      s.confirm(host.now);
    } else {
      break;
    }
  }
}

}  // namespace gyro::capture::sim
